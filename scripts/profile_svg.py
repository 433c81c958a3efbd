"""Profile plots (lines and markers) as plain SVG for docs/VERIFICATION.md, from the
"plots" entries of the verification records. No plotting library: the
output depends only on the record, so regenerating it gives the same bytes.

A plot is {"file", "title", "x_label", "y_label", "series": [{"label",
"style": "line" | "markers", "points": [[x, y], ...]}]}. Series whose labels
end in ", t = <time>" (or are "exact, t = <time>") share a colour per time;
marker series get one shape per label prefix (e.g. per resolution)."""
import math

PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"]
W, H = 720, 440
LEFT, RIGHT, TOP, BOTTOM = 70, 230, 40, 55


def nice_ticks(lo, hi, count=5):
    if hi <= lo:
        hi = lo + 1.0
    raw = (hi - lo) / count
    mag = 10 ** math.floor(math.log10(raw))
    step = min((m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw), default=10 * mag)
    first = math.ceil(lo / step - 1e-9) * step
    ticks = []
    t = first
    while t <= hi + 1e-9 * step:
        ticks.append(0.0 if abs(t) < 1e-12 * step else t)
        t += step
    return ticks


def fmt_tick(v):
    return f"{v:.4g}"


def esc(s):
    return s.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def split_label(label):
    if ", t = " in label:
        head, t = label.rsplit(", t = ", 1)
        return head, t
    return label, ""


def render(plot):
    series = plot["series"]
    xs = [p[0] for s in series for p in s["points"]]
    ys = [p[1] for s in series for p in s["points"]]
    x_lo, x_hi = min(xs + [0.0]), max(xs)
    y_lo, y_hi = min(ys), max(ys)
    pad = 0.03 * (x_hi - x_lo or 1.0)
    x_lo, x_hi = x_lo - (pad if x_lo < 0 else 0.0), x_hi + pad
    xt, yt = nice_ticks(x_lo, x_hi), nice_ticks(y_lo, y_hi)
    x_lo, x_hi = min(x_lo, xt[0]), max(x_hi, xt[-1])
    y_lo, y_hi = min(y_lo, yt[0]), max(y_hi, yt[-1])
    pw, ph = W - LEFT - RIGHT, H - TOP - BOTTOM

    def sx(x):
        return LEFT + (x - x_lo) / (x_hi - x_lo) * pw

    def sy(y):
        return TOP + ph - (y - y_lo) / (y_hi - y_lo) * ph

    times, shapes = [], []
    for s in series:
        head, t = split_label(s["label"])
        if t not in times:
            times.append(t)
        if s["style"] == "markers" and head not in shapes:
            shapes.append(head)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" '
           'font-family="sans-serif" font-size="12">',
           f'<rect width="{W}" height="{H}" fill="white"/>',
           f'<text x="{LEFT + pw / 2:.1f}" y="22" text-anchor="middle" font-size="14">{esc(plot["title"])}</text>']
    for t in xt:
        x = sx(t)
        out.append(f'<line x1="{x:.1f}" y1="{TOP}" x2="{x:.1f}" y2="{TOP + ph}" stroke="#e0e0e0"/>')
        out.append(f'<text x="{x:.1f}" y="{TOP + ph + 16}" text-anchor="middle">{fmt_tick(t)}</text>')
    for t in yt:
        y = sy(t)
        out.append(f'<line x1="{LEFT}" y1="{y:.1f}" x2="{LEFT + pw}" y2="{y:.1f}" stroke="#e0e0e0"/>')
        out.append(f'<text x="{LEFT - 6}" y="{y + 4:.1f}" text-anchor="end">{fmt_tick(t)}</text>')
    out.append(f'<rect x="{LEFT}" y="{TOP}" width="{pw}" height="{ph}" fill="none" stroke="black"/>')
    out.append(f'<text x="{LEFT + pw / 2:.1f}" y="{H - 14}" text-anchor="middle">{esc(plot["x_label"])}</text>')
    out.append(f'<text x="16" y="{TOP + ph / 2:.1f}" text-anchor="middle" '
               f'transform="rotate(-90 16 {TOP + ph / 2:.1f})">{esc(plot["y_label"])}</text>')

    def marker(shape, x, y, colour):
        if shape == 0:
            return f'<circle cx="{x:.1f}" cy="{y:.1f}" r="3.2" fill="none" stroke="{colour}" stroke-width="1.3"/>'
        if shape == 1:
            return (f'<rect x="{x - 2.8:.1f}" y="{y - 2.8:.1f}" width="5.6" height="5.6" fill="{colour}" '
                    'fill-opacity="0.6" stroke="none"/>')
        return (f'<path d="M {x:.1f} {y - 3.5:.1f} L {x + 3.5:.1f} {y + 3:.1f} L {x - 3.5:.1f} {y + 3:.1f} Z" '
                f'fill="none" stroke="{colour}"/>')

    legend = []
    for idx, s in enumerate(series):
        head, t = split_label(s["label"])
        colour = PALETTE[(times.index(t) if len(times) > 1 else idx) % len(PALETTE)]
        if s["style"] == "line":
            pts = " ".join(f"{sx(x):.1f},{sy(y):.1f}" for x, y in s["points"])
            out.append(f'<polyline points="{pts}" fill="none" stroke="{colour}" stroke-width="1.5"/>')
            legend.append(("line", 0, colour, s["label"]))
        else:
            shape = shapes.index(head) % 3
            out += [marker(shape, sx(x), sy(y), colour) for x, y in s["points"]]
            legend.append(("markers", shape, colour, s["label"]))
    lx, ly = LEFT + pw + 14, TOP + 6
    for k, (style, shape, colour, label) in enumerate(legend):
        y = ly + 16 * k
        if style == "line":
            out.append(f'<line x1="{lx}" y1="{y:.1f}" x2="{lx + 20}" y2="{y:.1f}" stroke="{colour}" stroke-width="1.5"/>')
        else:
            out.append(marker(shape, lx + 10, y, colour))
        out.append(f'<text x="{lx + 26}" y="{y + 4:.1f}">{esc(label)}</text>')
    out.append("</svg>")
    return "\n".join(out) + "\n"
