#include "lab/calibration/bracketing_root.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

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

  RootSample a, b;
  bool bracketed_from_start = false;
  if (opt.start && opt.exponent != 0.0) {
    // Step along the expected response until two points bracket the root.
    const double lo_u = std::min(opt.lower, opt.upper), hi_u = std::max(opt.lower, opt.upper);
    const double stronger = opt.exponent > 0 ? hi_u : lo_u;  // the bound of the larger q_u
    const double weaker = opt.exponent > 0 ? lo_u : hi_u;
    RootSample prev;
    bool have_prev = false;
    double u = std::clamp(*opt.start, lo_u, hi_u);
    while (remaining() > 0) {
      const RootSample x = evaluate({u})[0];
      record({x});
      if (converged()) return done(RootStatus::Converged, "");
      if (sign_of(x) == 0) break;  // a failed trial: fall back on the bounds
      if (have_prev && sign_of(prev) != sign_of(x)) {
        a = prev;
        b = x;
        bracketed_from_start = true;
        break;
      }
      // The next point: a secant through the last two values when it has
      // the expected direction, else the declared law; a collapse moves
      // halfway to the stronger bound. Never past a bound.
      double next;
      if (x.kind == Kind::BelowTarget) {
        next = 0.5 * (x.u + stronger);
      } else {
        double slope = opt.exponent;
        if (have_prev && prev.kind == Kind::Value && prev.u != x.u) {
          const double s = (x.f - prev.f) / (x.u - prev.u);
          if (s * opt.exponent > 0) slope = s;
        }
        next = std::clamp(x.u - x.f / slope, lo_u, hi_u);
      }
      const bool at_bound =
          std::abs(x.u - (sign_of(x) < 0 ? stronger : weaker)) <= 1e-12 * (1 + std::abs(x.u));
      if (at_bound)
        return done(RootStatus::Unreachable,
                    sign_of(x) < 0 ? "q_u is below the target at the bound of the strongest soil"
                                   : "q_u is above the target at the bound of the weakest soil");
      prev = x;
      have_prev = true;
      u = next;
    }
    if (!bracketed_from_start && remaining() <= 0)
      return done(RootStatus::OutOfTrials,
                  "the trial budget (max_trials) ran out before q_u reached the target");
  }
  if (!bracketed_from_start) {
    const std::size_t first = res.samples.size();
    record(evaluate({opt.lower, opt.upper}));
    a = res.samples[first];
    b = res.samples[first + 1];
    if (converged()) return done(RootStatus::Converged, "");
  }

  // A bound without a sign (a failed trial): bisect between it and the
  // other bound until a point has the other bound's opposite sign (a
  // bracket) — points with the good bound's sign replace it, failed points
  // replace the failed bound.
  while (sign_of(a) == 0 || sign_of(b) == 0) {
    if (sign_of(a) == 0 && sign_of(b) == 0)
      return done(RootStatus::Unreachable,
                  "the trials at both bounds failed, so the search has no direction");
    if (remaining() <= 0)
      return done(RootStatus::OutOfTrials, "out of trials while moving a failed bound inward");
    RootSample& bad = sign_of(a) == 0 ? a : b;
    RootSample& good = sign_of(a) == 0 ? b : a;
    const std::vector<RootSample> s = evaluate({0.5 * (bad.u + good.u)});
    record(s);
    if (converged()) return done(RootStatus::Converged, "");
    if (sign_of(s[0]) == sign_of(good))
      good = s[0];
    else
      bad = s[0];
  }
  if (sign_of(a) == sign_of(b)) {
    if (a.kind == Kind::BelowTarget && b.kind == Kind::BelowTarget)
      return done(RootStatus::Unreachable, "the specimen collapsed at both bounds");
    return done(RootStatus::Unreachable, sign_of(a) > 0 ? "q_u is above the target at both bounds"
                                                        : "q_u is below the target at both bounds");
  }

  // Bracket found. While an end is a collapse (a sign without a size),
  // bisect: no interpolation can use it.
  const auto step = [&](double u) -> std::optional<RootSample> {
    const std::vector<RootSample> s = evaluate({u});
    record(s);
    if (sign_of(s[0]) == 0) return std::nullopt;
    return s[0];
  };
  const auto failed_inside = [&](double u) {
    return done(RootStatus::Stalled,
                fmt::format("a trial inside the bracket failed (search coordinate {:g}), so the "
                            "search cannot tell which side of the target it is on",
                            u));
  };
  while (a.kind != Kind::Value || b.kind != Kind::Value) {
    if (remaining() <= 0) return done(RootStatus::OutOfTrials, "the trial budget (max_trials) ran out");
    const double u = 0.5 * (a.u + b.u);
    const auto x = step(u);
    if (converged()) return done(RootStatus::Converged, "");
    if (!x) return failed_inside(u);
    (sign_of(*x) == sign_of(a) ? a : b) = *x;
  }

  // Brent-Dekker (zeroin): inverse quadratic interpolation or secant when
  // they make good progress, bisection otherwise; b is the best point, c
  // the contrapoint (f(b), f(c) of opposite signs), a the previous b.
  double ua = a.u, fa = a.f, ub = b.u, fb = b.f;
  double uc = ua, fc = fa, d = ub - ua, e = d;
  const double u_tol = 1e-9 * (std::abs(opt.upper - opt.lower) + 1e-300);
  while (remaining() > 0) {
    if ((fb > 0) == (fc > 0)) {
      uc = ua;
      fc = fa;
      d = e = ub - ua;
    }
    if (std::abs(fc) < std::abs(fb)) {
      ua = ub, ub = uc, uc = ua;
      fa = fb, fb = fc, fc = fa;
    }
    const double xm = 0.5 * (uc - ub);
    if (std::abs(xm) <= u_tol)
      return done(RootStatus::Stalled,
                  "the bracket shrank to a point without q_u reaching the target: q_u "
                  "jumps across it there");
    if (std::abs(e) >= u_tol && std::abs(fa) > std::abs(fb)) {
      double p, q;
      const double sb = fb / fa;
      if (ua == uc) {  // secant
        p = 2 * xm * sb;
        q = 1 - sb;
      } else {  // inverse quadratic interpolation
        const double qa = fa / fc, r = fb / fc;
        p = sb * (2 * xm * qa * (qa - r) - (ub - ua) * (r - 1));
        q = (qa - 1) * (r - 1) * (sb - 1);
      }
      if (p > 0) q = -q;
      p = std::abs(p);
      if (2 * p < std::min(3 * xm * q - std::abs(u_tol * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = xm;
        e = d;
      }
    } else {
      d = xm;
      e = d;
    }
    ua = ub;
    fa = fb;
    ub += std::abs(d) > u_tol ? d : (xm > 0 ? u_tol : -u_tol);
    const auto x = step(ub);
    if (converged()) return done(RootStatus::Converged, "");
    if (!x) return failed_inside(ub);
    fb = x->f;
  }
  return done(RootStatus::OutOfTrials, "the trial budget (max_trials) ran out before q_u reached the target");
}

}  // namespace mpsoil::calibration
