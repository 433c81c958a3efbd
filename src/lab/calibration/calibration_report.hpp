#pragma once
// The report of a calibration: calibration.json (machine-readable),
// calibration.md (the trial table and the fitted values) and trials.svg
// (every trial's curve against the target), all in the study folder.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "lab/calibration/calibrate.hpp"

namespace mpsoil::calibration {

struct ReportContext {
  std::string input_name;  // the calibration file, or the built-in default
  int dimension = 3;
  double particle_spacing = 0;  // [m]
  std::string scheme;
  int trials_run = 0, trials_reused = 0;
  double wall_seconds = 0;
};

// Parameter value in its display unit: "18850 Pa*s", "1e-04".
std::string format_parameter(const FreeParameter& p, double value);

// What every calibration report says of its run, in calibration.json
// (trials, wall time, spacing, dimension, scheme) and calibration.md (the
// for_each value and the free parameters with their bounds).
void add_context_json(nlohmann::json& j, const ReportContext& context);
std::string settings_and_free_markdown(const CalibrationSpec& spec);

// `report_dir`: where the report goes; `study_dir`: where the trial folders are.
void write_calibration_report(const std::filesystem::path& report_dir, const std::filesystem::path& study_dir,
                              const CalibrationSpec& spec, const CalibrationOutcome& outcome,
                              const ReportContext& context);

}  // namespace mpsoil::calibration
