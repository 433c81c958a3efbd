#include "lab/calibration/fit_statistics.hpp"

#include <cmath>
#include <limits>

namespace mpsoil::calibration {

using Eigen::MatrixXd;
using Eigen::VectorXd;

const char* to_string(Determination d) {
  switch (d) {
    case Determination::Determined:
      return "determined";
    case Determination::Weak:
      return "weakly determined";
    case Determination::NotDetermined:
      return "not determined";
  }
  return "?";
}

namespace {
constexpr double kZ95 = 1.959963984540054;  // two-sided 95 % of the normal distribution
// Eigenvalues of J^T J below this share of the largest are directions the
// data do not see: 1e-10 is a sensitivity 1e-5 of the strongest, far below
// what a simulation's finite differences resolve.
constexpr double kNullRatio = 1e-10;
}  // namespace

namespace {
// How far from `value` the box lets a move along +d or -d go (the larger).
double extent_in_box(const VectorXd& d, const VectorXd& value, const VectorXd& lower, const VectorXd& upper) {
  double best = 0;
  for (const double sign : {1.0, -1.0}) {
    double t = std::numeric_limits<double>::infinity();
    for (Eigen::Index k = 0; k < d.size(); ++k) {
      const double dk = sign * d[k];
      if (std::abs(dk) < 1e-12) continue;
      t = std::min(t, (dk > 0 ? upper[k] - value[k] : lower[k] - value[k]) / dk);
    }
    if (std::isfinite(t)) best = std::max(best, t);
  }
  return best;
}
}  // namespace

FitStatistics fit_statistics(const MatrixXd& jacobian, const VectorXd& residuals,
                             const std::vector<bool>& log_scale, const VectorXd& value, const VectorXd& lower,
                             const VectorXd& upper) {
  const Eigen::Index n = jacobian.cols();
  FitStatistics s;
  s.residuals = static_cast<int>(jacobian.rows());
  s.parameters = static_cast<int>(n);
  s.chi_square = residuals.squaredNorm();
  const int dof = s.residuals - s.parameters;
  s.reduced_chi_square = dof > 0 ? s.chi_square / dof : 0.0;
  s.scale = std::max(1.0, s.reduced_chi_square);

  const MatrixXd a = jacobian.transpose() * jacobian;
  Eigen::SelfAdjointEigenSolver<MatrixXd> eig(a);
  const VectorXd lambda = eig.eigenvalues();
  const MatrixXd v = eig.eigenvectors();
  const double largest = n > 0 ? lambda.maxCoeff() : 0.0;
  MatrixXd seen = MatrixXd::Zero(n, n), unseen = MatrixXd::Zero(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    if (largest > 0 && lambda[j] > kNullRatio * largest) {
      seen += s.scale * v.col(j) * v.col(j).transpose() / lambda[j];
      continue;
    }
    s.null_directions.push_back(v.col(j));
    const double extent = extent_in_box(v.col(j), value, lower, upper) / kZ95;
    unseen += extent * extent * v.col(j) * v.col(j).transpose();
  }
  if (!s.null_directions.empty())
    for (Eigen::Index j = 0; j < n; ++j)
      if (lambda[j] > kNullRatio * largest) {
        s.determined_directions.push_back(v.col(j));
        s.determined_half_width_95.push_back(kZ95 * std::sqrt(s.scale / lambda[j]));
      }
  s.covariance = seen + unseen;
  s.correlation = MatrixXd::Constant(n, n, std::numeric_limits<double>::quiet_NaN());
  for (Eigen::Index k = 0; k < n; ++k) {
    ParameterStatistics p;
    p.sensitivity = std::sqrt(std::max(a(k, k), 0.0));
    p.standard_error = std::sqrt(std::max(s.covariance(k, k), 0.0));
    p.half_width_95 = kZ95 * p.standard_error;
    p.unseen_share = s.covariance(k, k) > 0 ? unseen(k, k) / s.covariance(k, k) : 0.0;
    // Interval widths comparable across parameters: a factor on a log
    // scale, a share of the value on a linear one.
    const bool is_log = log_scale[static_cast<std::size_t>(k)];
    const double width = is_log ? p.half_width_95 : p.half_width_95 / std::abs(value[k]);
    const double determined = is_log ? std::log(1.25) : 0.25, weak = is_log ? std::log(3.0) : 2.0;
    p.determination = !(width <= weak)      ? Determination::NotDetermined
                      : width <= determined ? Determination::Determined
                                            : Determination::Weak;
    s.params.push_back(p);
  }
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index k = 0; k < n; ++k)
      if (s.covariance(i, i) > 0 && s.covariance(k, k) > 0)
        s.correlation(i, k) = s.covariance(i, k) / std::sqrt(s.covariance(i, i) * s.covariance(k, k));
  return s;
}

}  // namespace mpsoil::calibration
