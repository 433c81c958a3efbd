#include "lab/calibration/bracketing_root.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace mpsoil::calibration {

namespace {

using Kind = RootSample::Kind;

bool within(const RootSample& s, double tol) {
  return s.kind == Kind::Value && std::abs(std::exp(s.f) - 1.0) <= tol;
}

// Sign of a sample: +1 above the target, -1 below; 0 without a sign.
int sign_of(const RootSample& s) {
  if (s.kind == Kind::BelowTarget) return -1;
  if (s.kind == Kind::Unknown) return 0;
  return s.f > 0 ? 1 : -1;
}

double closeness(const RootSample& s) {
  return s.kind == Kind::Value ? std::abs(std::exp(s.f) - 1.0) : std::numeric_limits<double>::infinity();
}

}  // namespace

RootSearchResult find_root(
    const RootSearchOptions& opt,
    const std::function<std::vector<RootSample>(const std::vector<double>&)>& evaluate) {
  RootSearchResult res;
  const auto record = [&](const std::vector<RootSample>& batch) {
    for (const RootSample& s : batch) {
      res.samples.push_back(s);
      const int i = static_cast<int>(res.samples.size()) - 1;
      if (res.best < 0 || closeness(s) < closeness(res.samples[res.best])) res.best = i;
    }
  };
  const auto done = [&](RootStatus st, std::string msg) {
    res.status = st;
    res.message = std::move(msg);
    return res;
  };
  const auto converged = [&] { return res.best >= 0 && within(res.samples[res.best], opt.tolerance); };
  const auto remaining = [&] { return opt.max_evaluations - static_cast<int>(res.samples.size()); };

  record(evaluate({opt.lower, opt.upper}));
  RootSample a = res.samples[0], b = res.samples[1];
  if (converged()) return done(RootStatus::Converged, "");

  // A bound without a sign (a failed trial) moves halfway inward until it has one.
  while (sign_of(a) == 0 || sign_of(b) == 0) {
    if (sign_of(a) == 0 && sign_of(b) == 0)
      return done(RootStatus::Unreachable,
                  "the trials at both bounds failed, so the search has no direction");
    if (remaining() <= 0)
      return done(RootStatus::OutOfTrials, "out of trials while moving a failed bound inward");
    RootSample& bad = sign_of(a) == 0 ? a : b;
    const RootSample& good = sign_of(a) == 0 ? b : a;
    const double u = 0.5 * (bad.u + good.u);
    const std::vector<RootSample> s = evaluate({u});
    record(s);
    if (converged()) return done(RootStatus::Converged, "");
    bad = s[0];
  }
  if (sign_of(a) == sign_of(b)) {
    if (a.kind == Kind::BelowTarget && b.kind == Kind::BelowTarget)
      return done(RootStatus::Unreachable, "the specimen collapsed at both bounds");
    return done(RootStatus::Unreachable, sign_of(a) > 0 ? "q_u is above the target at both bounds"
                                                        : "q_u is below the target at both bounds");
  }

  // Bracket: lo below the target, hi above (either may be the larger u).
  RootSample lo = sign_of(a) < 0 ? a : b, hi = sign_of(a) < 0 ? b : a;
  double f_lo_scale = 1.0, f_hi_scale = 1.0;          // Illinois: halve the value of an end kept twice
  int last_kept = 0;                                  // -1: lo kept last time, +1: hi kept
  std::vector<double> widths{std::abs(hi.u - lo.u)};  // the bracket's width before each step
  RootSample previous = lo;  // the last end replaced, for inverse quadratic interpolation
  bool have_previous = false;
  while (remaining() > 0) {
    const double width = std::abs(hi.u - lo.u);
    if (width <= 1e-12 * (1.0 + std::abs(lo.u)))
      return done(RootStatus::Stalled,
                  "the bracket shrank to a point without q_u reaching the target: q_u "
                  "jumps across it there");
    double u;
    const bool sized = lo.kind == Kind::Value && hi.kind == Kind::Value;
    const std::size_t n = widths.size();
    const bool slow = n >= 3 && width > 0.5 * widths[n - 3];  // two steps did not halve the bracket
    if (!sized || slow) {
      u = 0.5 * (lo.u + hi.u);
    } else {
      const double fl = lo.f * f_lo_scale, fh = hi.f * f_hi_scale;
      u = lo.u - fl * (hi.u - lo.u) / (fh - fl);  // secant (regula falsi)
      if (have_previous && previous.kind == Kind::Value && previous.f != lo.f && previous.f != hi.f &&
          f_lo_scale == 1.0 && f_hi_scale == 1.0) {
        // Inverse quadratic interpolation through the ends and the last point.
        const double x0 = lo.u, x1 = hi.u, x2 = previous.u, y0 = lo.f, y1 = hi.f, y2 = previous.f;
        const double iqi = x0 * y1 * y2 / ((y0 - y1) * (y0 - y2)) + x1 * y0 * y2 / ((y1 - y0) * (y1 - y2)) +
                           x2 * y0 * y1 / ((y2 - y0) * (y2 - y1));
        if (std::isfinite(iqi) && (iqi - lo.u) * (iqi - hi.u) < 0) u = iqi;
      }
      // Keep clear of the ends: a step onto an end learns nothing.
      const double lo_u = std::min(lo.u, hi.u), hi_u = std::max(lo.u, hi.u);
      u = std::clamp(u, lo_u + 0.01 * width, hi_u - 0.01 * width);
    }
    const std::vector<RootSample> s = evaluate({u});
    record(s);
    if (converged()) return done(RootStatus::Converged, "");
    const RootSample& x = s[0];
    if (sign_of(x) == 0)
      return done(RootStatus::Stalled,
                  fmt::format("a trial inside the bracket failed (search coordinate {:g}), so "
                              "the search cannot tell which side of the target it is on",
                              x.u));
    if (sign_of(x) < 0) {
      previous = lo;
      lo = x;
      f_lo_scale = 1.0;
      if (last_kept == 1) f_hi_scale *= 0.5;
      last_kept = 1;
    } else {
      previous = hi;
      hi = x;
      f_hi_scale = 1.0;
      if (last_kept == -1) f_lo_scale *= 0.5;
      last_kept = -1;
    }
    have_previous = true;
    widths.push_back(std::abs(hi.u - lo.u));
  }
  return done(RootStatus::OutOfTrials, "the trial budget (max_trials) ran out before q_u reached the target");
}

}  // namespace mpsoil::calibration
