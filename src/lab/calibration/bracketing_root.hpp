#pragma once
// A bracketing, safeguarded root finder for one calibration parameter:
// finds u in [lower, upper] with f(u) = 0, where f = log(q_u / target) and
// u is the search coordinate (log of the parameter for the soil's
// viscosities). q_u of the rigid-state soil is close to a power of eta_p,
// so f is close to linear in u and the interpolation steps land near the
// root at once; bisection guards the rest.
//
// A trial that collapsed has no strength: it counts as below the target
// (f = -inf, a sign without a size), so it still narrows the bracket. A
// trial that failed has no sign: at a bound, the bound moves inward.
#include <functional>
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
};

enum class RootStatus { Converged, Unreachable, OutOfTrials, Stalled };

struct RootSearchResult {
  RootStatus status = RootStatus::OutOfTrials;
  std::vector<RootSample> samples;  // in order of evaluation
  int best = -1;                    // index of the sample closest to the target
  std::string message;
};

// `evaluate` runs a batch of points (they may run at once) and returns one
// sample per point, in order. The first batch is both bounds.
RootSearchResult find_root(
    const RootSearchOptions& options,
    const std::function<std::vector<RootSample>(const std::vector<double>&)>& evaluate);

}  // namespace mpsoil::calibration
