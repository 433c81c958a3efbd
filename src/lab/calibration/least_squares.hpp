#pragma once
// Weighted nonlinear least squares for a joint calibration: minimises
// sum_i r_i(u)^2 over a box, where r_i = (simulated - measured) / sigma for
// every target and u are the free parameters in search coordinates (log of
// the value for those that span decades). Levenberg-Marquardt with a
// finite-difference Jacobian at the start, Broyden's rank-one updates on
// the way (each step costs one evaluation, not n + 1), and a fresh
// finite-difference Jacobian at the fit, which the statistics
// (fit_statistics.hpp) need. Evaluations come in batches, so the
// finite-difference points run in parallel.
#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace mpsoil::calibration {

struct LeastSquaresOptions {
  std::vector<double> start, lower, upper;  // search coordinates
  // Forward-difference step in search coordinates (0.05: 5 % of a log-scale
  // parameter); stepped backwards where the forward point leaves the box.
  double step = 0.05;
  // Stop when the next step would move no parameter by more than this
  // (search coordinates), or an accepted one lowered the sum of squares by
  // under 1e-3 of it.
  double step_tolerance = 0.01;
  // Stop, too, when the next step is expected to lower the sum of squares
  // (residuals in units of their uncertainties) by less than this.
  double chi_square_gain = 0.1;
  int max_evaluations = 10;  // parameter vectors, the final Jacobian's included
};

// One evaluation: the residuals at u, or nullopt when the simulation gave
// none (it failed or collapsed).
using Residuals = std::optional<Eigen::VectorXd>;
// Evaluates a batch of parameter vectors (one call, so they may run at once).
using BatchEvaluator = std::function<std::vector<Residuals>(const std::vector<Eigen::VectorXd>&)>;

struct LeastSquaresResult {
  Eigen::VectorXd best;       // search coordinates of the lowest sum of squares
  Eigen::VectorXd residuals;  // at best
  int best_evaluation = -1;                // index into `evaluated`
  std::vector<Eigen::VectorXd> evaluated;  // every parameter vector, in the order asked for
  // d r / d u at best: by forward differences at best when the budget
  // allowed (jacobian_at_best), else the last Broyden estimate.
  Eigen::MatrixXd jacobian;
  bool jacobian_at_best = false;
  std::vector<double> jacobian_steps;  // the step of each column (signed)
  int jacobian_evaluations = 0;        // evaluations spent on finite differences
  bool converged = false;
  std::string message;  // why it stopped
};

// Throws std::runtime_error when the start itself has no residuals.
LeastSquaresResult least_squares(const LeastSquaresOptions& options, const BatchEvaluator& evaluate);

}  // namespace mpsoil::calibration
