#pragma once
// Derivative-free minimisation over a box with NLopt, for calibrations with
// several free parameters or a curve target. The search runs in the unit
// cube (each parameter mapped from its bounds, on a log scale where it
// spans decades), so one step size suits every parameter.
#include <functional>
#include <string>
#include <vector>

namespace mpsoil::calibration {

struct MinimiseOptions {
  std::string algorithm = "bobyqa";  // bobyqa, cobyla, sbplx, neldermead
  std::vector<double> start;         // in [0, 1]^n
  int max_evaluations = 40;
  double initial_step = 0.25;
};

struct MinimiseResult {
  std::vector<double> best;
  double best_value = 0;
  int evaluations = 0;
  bool stopped_by_objective = false;  // the objective said the target is met
  std::string nlopt_result;
};

// `objective(z, stop)` returns the value at z; setting stop = true ends the
// search (the target is met). Exceptions from it end the search and pass on.
MinimiseResult minimise(const MinimiseOptions& options,
                        const std::function<double(const std::vector<double>& z, bool& stop)>& objective);

}  // namespace mpsoil::calibration
