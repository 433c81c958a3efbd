#pragma once
// The calibration itself: turns the spec into trials, steers them with the
// root finder (one parameter, strength target) or NLopt (the rest), and
// says what it found. Every trial goes through the executor, so it is
// journalled, reused on --resume and spread over the ranks.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lab/calibration/calibration_spec.hpp"
#include "lab/trials/trial_executor.hpp"

namespace mpsoil::calibration {

struct CalibrationOutcome {
  std::vector<trials::TrialResult> trials;  // in the order the search asked for them
  std::vector<std::vector<double>> values;  // free-parameter values of each trial [SI]
  int best = -1;                            // index into trials: the closest to the target
  bool converged = false;
  std::string method;   // "bracketing root finder", "NLopt bobyqa", ...
  std::string message;  // why it stopped without converging
};

// The trial settings for free-parameter values `x` [SI].
std::vector<trials::Setting> trial_settings(const CalibrationSpec& spec, const std::vector<double>& x);

// How far a trial is from the target: the objective the search minimises
// (0 = on target). Collapsed and failed trials count as q_u = 0.
double objective(const CalibrationSpec& spec, const trials::TrialResult& r, const uct::Curve& curve);
// Whether a trial meets every tolerance of the spec.
bool meets_target(const CalibrationSpec& spec, const trials::TrialResult& r, const uct::Curve& curve);
// RMS gap between a trial's curve and the target curve, over the target's
// points, relative to the target's peak stress; points past the end of the
// trial's curve count as zero stress.
double curve_gap(const uct::Curve& target, const uct::Curve& trial);

// `start` are the free parameters' base values (clamped into the bounds):
// the start of an NLopt search.
CalibrationOutcome calibrate(const CalibrationSpec& spec, const std::vector<double>& start,
                             trials::TrialExecutor& executor, const std::filesystem::path& study_dir);

}  // namespace mpsoil::calibration
