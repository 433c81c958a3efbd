#pragma once
// A bracketing, safeguarded root finder for one calibration parameter:
// finds u in [lower, upper] with f(u) = 0, where f = log(q_u / target) and
// u is the search coordinate (log of the parameter for the soil's
// viscosities). q_u of the rigid-state soil is close to a power of eta_p,
// so f is close to linear in u and the interpolation steps land near the
// root at once; bisection guards the rest.
//
// With a start value and the response's exponent, the first trials step
// along the expected law q_u ~ x^k (the paper's soil: 2 trials from Table
// 1's eta_p); without them, both bounds run first, at once.
//
// A trial that collapsed has no strength: it counts as below the target
// (f = -inf, a sign without a size), so it still narrows the bracket. A
// trial that failed has no sign: at a bound, the bound moves inward.
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace mpsoil::calibration {

struct RootSample {
  enum class Kind { Value, BelowTarget, Unknown };
  double u = 0;
  Kind kind = Kind::Unknown;
  double f = 0;  // log(q_u / target) when kind == Value
};

struct RootSearchOptions {
  double lower = 0, upper = 1;  // search coordinates of the bounds
  double tolerance = 0.01;      // |q_u / target - 1|
  int max_evaluations = 8;
  // Where to start, and how q_u responds: f ~ exponent (u - u_start) (q_u
  // proportional to the parameter to this power, as the rigid-state soil
  // gives). With a start, the search first steps along that law (then a
  // secant) until it brackets the root, and only then runs Brent inside
  // the bracket; without one, it brackets with both bounds at once.
  std::optional<double> start;
  double exponent = 0.0;
};

enum class RootStatus { Converged, Unreachable, OutOfTrials, Stalled };

struct RootSearchResult {
  RootStatus status = RootStatus::OutOfTrials;
  std::vector<RootSample> samples;  // in order of evaluation
  int best = -1;                    // index of the sample closest to the target
  std::string message;
};

// `evaluate` runs a batch of points (they may run at once) and returns one
// sample per point, in order.
RootSearchResult find_root(
    const RootSearchOptions& options,
    const std::function<std::vector<RootSample>(const std::vector<double>&)>& evaluate);

}  // namespace mpsoil::calibration
