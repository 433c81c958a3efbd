#pragma once
// A joint calibration: the free parameters fitted to every target of
// [[calibrate.targets]] at once by weighted least squares
// (least_squares.hpp), each evaluation one simulation per distinct target
// setting (a UCT at each rate), run as one batch of trials; then the
// parameters' intervals, correlations and what the data do not determine
// (fit_statistics.hpp).
#include <filesystem>
#include <string>
#include <vector>

#include "lab/calibration/calibration_spec.hpp"
#include "lab/calibration/fit_statistics.hpp"
#include "lab/calibration/least_squares.hpp"
#include "lab/trials/trial_executor.hpp"

namespace mpsoil::calibration {

// Targets with the same settings share one simulation per evaluation.
struct RunGroup {
  std::vector<trials::Setting> settings;
  std::vector<int> targets;  // indices into spec.targets
  std::string label;         // "strain_rate = 10 %/min", or "base test"
};
std::vector<RunGroup> run_groups(const std::vector<JointTarget>& targets);

// The fit's coordinate of a free parameter: ln(value) on a log scale, else
// value / (upper - lower), so that one step size suits every parameter.
double joint_coordinate(const FreeParameter& p, double value);
double joint_value(const FreeParameter& p, double coordinate);

struct JointOutcome {
  std::vector<RunGroup> groups;
  LeastSquaresResult fit;
  FitStatistics statistics;
  std::vector<std::vector<double>> values;               // each evaluation's free values [SI]
  std::vector<std::vector<trials::TrialResult>> trials;  // each evaluation's trials, by group
  std::vector<double> fitted;                            // [SI], the best evaluation's
  std::vector<double> lower_95, upper_95;                // [SI]; +-inf: not determined
  int best = -1;                                         // evaluation index
  bool converged = false;
  std::string message;
  int simulations() const;
};

// The least budget (simulations) of a joint fit: the start and its
// finite differences, one step, and the differences at the fit.
int minimum_joint_trials(const CalibrationSpec& spec);

// The trial settings of group `g` for free values `x` [SI].
std::vector<trials::Setting> joint_trial_settings(const CalibrationSpec& spec, const RunGroup& g,
                                                  const std::vector<double>& x);

JointOutcome calibrate_jointly(const CalibrationSpec& spec, const std::vector<double>& start,
                               trials::TrialExecutor& executor, const std::filesystem::path& study_dir);

}  // namespace mpsoil::calibration
