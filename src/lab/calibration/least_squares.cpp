#include "lab/calibration/least_squares.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mpsoil::calibration {

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

VectorXd clamp_to(const VectorXd& u, const LeastSquaresOptions& o) {
  VectorXd c = u;
  for (Eigen::Index k = 0; k < u.size(); ++k) c[k] = std::clamp(u[k], o.lower[k], o.upper[k]);
  return c;
}

// The finite-difference points around u: one per parameter, stepped
// forwards, or backwards where forwards has less room in the box.
std::vector<VectorXd> difference_points(const VectorXd& u, const LeastSquaresOptions& o,
                                        std::vector<double>& steps) {
  std::vector<VectorXd> points;
  steps.clear();
  for (Eigen::Index k = 0; k < u.size(); ++k) {
    const double room_up = o.upper[k] - u[k], room_down = u[k] - o.lower[k];
    double h =
        room_up >= o.step || room_up >= room_down ? std::min(o.step, room_up) : -std::min(o.step, room_down);
    if (h == 0) h = o.step;  // a box of zero width: nothing to learn, but no division by zero
    VectorXd p = u;
    p[k] += h;
    points.push_back(p);
    steps.push_back(h);
  }
  return points;
}

// Forward-difference Jacobian from the residuals at u (r) and at its
// difference points; a point without residuals leaves its column zero.
MatrixXd difference_jacobian(const VectorXd& r, const std::vector<Residuals>& at_points,
                             const std::vector<double>& steps, std::string& missing) {
  MatrixXd j = MatrixXd::Zero(r.size(), static_cast<Eigen::Index>(steps.size()));
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (!at_points[k] || at_points[k]->size() != r.size()) {
      missing += fmt::format("{}{}", missing.empty() ? "" : ", ", k);
      continue;
    }
    j.col(static_cast<Eigen::Index>(k)) = (*at_points[k] - r) / steps[k];
  }
  return j;
}

}  // namespace

LeastSquaresResult least_squares(const LeastSquaresOptions& o, const BatchEvaluator& evaluate) {
  const auto n = static_cast<Eigen::Index>(o.start.size());
  LeastSquaresResult res;
  VectorXd u = clamp_to(Eigen::Map<const VectorXd>(o.start.data(), n), o);

  // The start and its finite differences, in one batch.
  std::vector<double> steps;
  std::vector<VectorXd> batch{u};
  for (VectorXd& p : difference_points(u, o, steps)) batch.push_back(std::move(p));
  std::vector<Residuals> results = evaluate(batch);
  res.evaluated = batch;
  res.jacobian_evaluations = static_cast<int>(n);
  if (!results[0]) throw std::runtime_error("the simulation at the start values gave no result");
  VectorXd r = *results[0];
  std::string missing;
  MatrixXd jac = difference_jacobian(r, {results.begin() + 1, results.end()}, steps, missing);
  res.jacobian_steps = steps;
  double cost = r.squaredNorm();
  res.best_evaluation = 0;
  int evaluations = static_cast<int>(n) + 1;

  double lambda = 1e-3;
  const int reserve = static_cast<int>(n);  // for the Jacobian at the fit
  while (true) {
    const MatrixXd a = jac.transpose() * jac;
    const VectorXd g = jac.transpose() * r;
    // Marquardt's scaling by diag(J^T J), floored so that a parameter that
    // changes no residual is not moved (its step is ~0, not undefined).
    VectorXd d = a.diagonal();
    const double floor = std::max(1e-12 * d.maxCoeff(), 1e-300);
    for (Eigen::Index k = 0; k < n; ++k) d[k] = std::max(d[k], floor);
    MatrixXd damped = a;
    damped.diagonal() += lambda * d;
    const VectorXd u_new = clamp_to(u + damped.ldlt().solve(-g), o);
    const VectorXd delta = u_new - u;
    // What the linear model expects the step to gain. The residuals are in
    // units of their uncertainties, so a gain under 0.1 in chi-square is far
    // below what the data resolve (a one-sigma move of a parameter is 1).
    const double predicted = -(2 * g.dot(delta) + delta.dot(a * delta));
    if (predicted < o.chi_square_gain) {
      res.converged = true;
      res.message = fmt::format(
          "the next step would lower chi² by {:.2g}, under {:g}: below what the "
          "uncertainties resolve",
          std::max(predicted, 0.0), o.chi_square_gain);
      break;
    }
    if (delta.lpNorm<Eigen::Infinity>() < o.step_tolerance) {
      res.converged = true;
      res.message = fmt::format("the next step moves no parameter by more than {:g}", o.step_tolerance);
      break;
    }
    if (evaluations + 1 + reserve > o.max_evaluations) {
      res.message = fmt::format(
          "the budget of {} evaluations ran out ({} used, {} kept for the sensitivities at the fit)",
          o.max_evaluations, evaluations, reserve);
      break;
    }
    const Residuals r_new = evaluate({u_new})[0];
    res.evaluated.push_back(u_new);
    ++evaluations;
    if (!r_new || r_new->size() != r.size()) {
      lambda *= 10;  // the step went where the simulation fails: a shorter one
      continue;
    }
    jac += ((*r_new - r - jac * delta) * delta.transpose()) / delta.squaredNorm();  // Broyden
    const double c_new = r_new->squaredNorm();
    if (c_new < cost) {
      const double decrease = cost - c_new;
      u = u_new, r = *r_new;
      const double before = cost;
      cost = c_new;
      res.best_evaluation = static_cast<int>(res.evaluated.size()) - 1;
      lambda = std::max(lambda / 3, 1e-9);
      if (decrease < 1e-3 * before) {
        res.converged = true;
        res.message = "the last step lowered the sum of squares by under 0.1 %";
        break;
      }
    } else {
      lambda *= 4;
    }
  }

  // The sensitivities at the fit.
  if (res.best_evaluation == 0) {
    res.jacobian_at_best = missing.empty();
  } else if (evaluations + reserve <= o.max_evaluations) {
    std::vector<VectorXd> points = difference_points(u, o, steps);
    const std::vector<Residuals> at = evaluate(points);
    res.evaluated.insert(res.evaluated.end(), points.begin(), points.end());
    res.jacobian_evaluations += static_cast<int>(n);
    missing.clear();
    jac = difference_jacobian(r, at, steps, missing);
    res.jacobian_steps = steps;
    res.jacobian_at_best = missing.empty();
  }
  if (!missing.empty())
    res.message += fmt::format("; the finite differences of parameter(s) {} gave no result", missing);
  res.best = u;
  res.residuals = r;
  res.jacobian = jac;
  return res;
}

}  // namespace mpsoil::calibration
