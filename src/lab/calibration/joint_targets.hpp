#pragma once
// The targets of a joint calibration: `[[calibrate.targets]]` of a
// calibration file, each a measurement of the lab test run with settings of
// its own (a UCT at its own strain rate, ...): a named result of the test
// with its value and uncertainty, or a measured curve with the uncertainty
// of each point. Every target turns a trial into residuals
// sqrt(weight) (simulated - measured) / uncertainty, the terms of the
// least-squares fit (least_squares.hpp).
#include <toml++/toml.h>

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "lab/calibration/free_parameters.hpp"
#include "lab/trials/study_input.hpp"
#include "params/param_spec.hpp"

namespace mpsoil::calibration {

struct JointTarget {
  std::string name;
  std::vector<trials::Setting> settings;    // the test's keys of this target, as --set paths
  const lab::ResultSpec* result = nullptr;  // a scalar target; nullptr: a curve
  double value = 0;                         // [SI]
  double uncertainty = 0;                   // one standard deviation [SI]; of each point for a curve
  uct::Curve curve;                         // (strain, stress [Pa])
  std::string curve_file;
  double weight = 1;
  SourceLocation where;

  int residual_count() const { return result ? 1 : static_cast<int>(curve.size()); }
  // "q_u = 64.69 kPa +- 1.3 kPa" or "curve tsukuba.csv (12 points, +- 1.3 kPa)".
  std::string describe() const;
  // The measurement in shown units, e.g. "64.69 kPa".
  std::string shown(double si) const;
};

// [[calibrate.targets]]: one table per target (docs/scenario.md).
const params::Schema& calibrate_target_schema();

// Reads `targets` (file:line errors); `free`: a target may not set a free parameter.
std::vector<JointTarget> read_joint_targets(toml::array targets, const trials::StudyInput& input,
                                            const std::vector<FreeParameter>& free);

// The target's residuals from its trial (and the trial's curve for a curve
// target); nullopt when the trial gave no such result.
std::optional<Eigen::VectorXd> target_residuals(const JointTarget& target, const trials::TrialResult& trial,
                                                const uct::Curve& trial_curve);
// What the trial gave for a scalar target [SI], if anything.
std::optional<double> simulated_value(const JointTarget& target, const trials::TrialResult& trial);

}  // namespace mpsoil::calibration
