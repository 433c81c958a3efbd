#pragma once
// The report of a joint calibration, in the report folder: calibration.json
// (machine-readable), calibration.md and report.html (targets, fitted
// values with 95 % intervals, what the data do not determine, the
// correlation matrix, the sensitivities, every evaluation), fit.svg (the
// fitted model's curves against the measured ones) and material.toml.
#include <filesystem>
#include <string>

#include "lab/calibration/calibration_report.hpp"
#include "lab/calibration/joint_calibration.hpp"
#include "lab/trials/study_input.hpp"

namespace mpsoil::calibration {

// One line per parameter the data leave undetermined, with the tests that
// would determine it; empty when every parameter is determined.
std::vector<std::string> undetermined_notes(const CalibrationSpec& spec, const JointOutcome& out);

// "yield_stress = 60.1 kPa [59.3, 60.9] (determined)".
std::string fitted_parameter_text(const CalibrationSpec& spec, const JointOutcome& out, std::size_t k);

void write_joint_report(const std::filesystem::path& report_dir, const std::filesystem::path& study_dir,
                        const trials::StudyInput& input, const CalibrationSpec& spec, const JointOutcome& out,
                        const ReportContext& context);

}  // namespace mpsoil::calibration
