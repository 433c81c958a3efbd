#pragma once
// What a calibration fits and to what: the [calibrate] table of a
// calibration file (a lab test's file, a UCT file by default, with this one
// more table), or the flags of `mpsoil calibrate`, which set the same keys.
// It fits the test's strength result q_u (and eps_f, or its curve).
#include <optional>
#include <string>
#include <vector>

#include "lab/calibration/free_parameters.hpp"
#include "lab/calibration/joint_targets.hpp"
#include "lab/sweep/sweep_spec.hpp"
#include "lab/trials/study_input.hpp"
#include "lab/uct/measured_curve.hpp"
#include "lab/uct/uct_test.hpp"
#include "params/param_spec.hpp"

namespace mpsoil::calibration {

struct CalibrationSpec {
  std::optional<double> target_qu;      // [Pa]
  std::optional<double> target_strain;  // eps_f [-]
  uct::Curve target_curve;              // (strain, stress [Pa]); empty: none
  std::string target_curve_file;
  const lab::LabTestInfo* test = nullptr;  // the test every trial runs; its section sets the parameters
  std::vector<FreeParameter> free;
  std::optional<double> fixed_yield_stress;  // tau_y set for every trial (the paper's method)
  double tolerance = 0.01, strain_tolerance = 0.05, curve_tolerance = 0.02, strain_weight = 1.0;
  int max_trials = 12;
  std::string optimizer;  // for several free parameters or a curve target
  // [calibrate.for_each]: one calibration per value of this key (e.g. per
  // particle size, the paper's Table 3); none: one calibration.
  std::optional<sweep::SweepAxis> for_each;
  // Settings every trial of this calibration carries besides the free
  // parameters (the for_each value).
  std::vector<trials::Setting> extra_settings;
  // [[calibrate.targets]]: a joint calibration over these measurements
  // (joint_calibration.hpp); empty: the single target above.
  std::vector<JointTarget> targets;
  double difference_step = 0.05, step_tolerance = 0.01;  // of the joint fit (least_squares.hpp)
  bool joint() const { return !targets.empty(); }
  // Whether this is the one-parameter strength problem (a root, not a fit).
  bool root_problem() const {
    return !joint() && free.size() == 1 && target_qu && !target_strain && target_curve.empty();
  }
};

const params::Schema& calibrate_schema();

// What a calibration reads of a trial: the strength q_u and the strain
// eps_f at it, when the trial gave them (lab/uct/uct_test.hpp).
inline std::optional<double> trial_qu(const trials::TrialResult& r) { return r.result(uct::kStrengthResult); }
inline std::optional<double> trial_eps_f(const trials::TrialResult& r) {
  return r.result(uct::kFailureStrainResult);
}
// A strength the search may use: the test ran, carried load and gave q_u.
inline bool has_strength(const trials::TrialResult& r) { return r.has_result(uct::kStrengthResult); }

// Reads and checks [calibrate] of `input` (InputError with file:line and
// key), including the bounds and the target curve.
CalibrationSpec read_calibration_spec(const trials::StudyInput& input);

}  // namespace mpsoil::calibration
