#pragma once
// What a least-squares fit says about its parameters: the linearised
// covariance (J^T J)^-1 from the sensitivities at the fit, scaled by the
// reduced chi-square when the data scatter more than their stated
// uncertainties (never narrowed when they scatter less), 95 % intervals,
// the correlation matrix, and which parameters the data do not determine.
// Along a direction that changes no residual (J^T J singular there) only
// the search box limits the parameters: such a direction adds its extent
// to the box's edge, taken as a 95 % half-width, to the covariance, so that
// every interval is finite and says how far the bounds alone let a
// parameter go.
#include <Eigen/Dense>
#include <string>
#include <vector>

namespace mpsoil::calibration {

enum class Determination {
  Determined,     // 95 % interval within a factor 1.25 (log) or +-25 % (linear)
  Weak,           // within a factor 3 (log) or +-200 % (linear)
  NotDetermined,  // wider, or along a direction the data do not see
};
const char* to_string(Determination d);

struct ParameterStatistics {
  double standard_error = 0;  // search coordinates
  double half_width_95 = 0;   // 1.96 standard errors
  // The share of the variance that comes from directions the data do not
  // see (the bounds' extent): near 1, only the bounds limit the parameter.
  double unseen_share = 0;
  // How much the residuals move per unit of this parameter alone,
  // sqrt((J^T J)_kk): 0 when no target responds to it.
  double sensitivity = 0;
  Determination determination = Determination::NotDetermined;
};

struct FitStatistics {
  int residuals = 0, parameters = 0;
  double chi_square = 0;          // sum of squared residuals
  double reduced_chi_square = 0;  // chi_square / (residuals - parameters); 0 without degrees of freedom
  double scale = 1;               // covariance factor: max(1, reduced chi-square)
  std::vector<ParameterStatistics> params;
  Eigen::MatrixXd covariance;  // search coordinates
  Eigen::MatrixXd correlation;
  // Directions of parameter space (unit vectors, search coordinates) along
  // which the residuals do not change: what the data cannot tell apart.
  std::vector<Eigen::VectorXd> null_directions;
  // Where there are such directions: the combinations the data do fix
  // (the other eigenvectors of J^T J) and the 95 % half-width of each.
  std::vector<Eigen::VectorXd> determined_directions;
  std::vector<double> determined_half_width_95;
};

// `log_scale[k]`: parameter k is the log of its value (its interval is a
// factor); otherwise relative widths are taken against |value[k]|. `value`,
// `lower`, `upper`: the fit and the search box, in search coordinates.
FitStatistics fit_statistics(const Eigen::MatrixXd& jacobian, const Eigen::VectorXd& residuals,
                             const std::vector<bool>& log_scale, const Eigen::VectorXd& value,
                             const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);

}  // namespace mpsoil::calibration
