#pragma once
// material.toml of a calibration: the fitted material as a material file
// (scenario/material_file.hpp), the soil of the best trial with every value
// it ran with, and [calibrated]: the test, scheme, particle spacing and
// dimension it was fitted under, the target and what the best trial gave.
// A scenario takes it with `[materials.NAME] from = ".../material.toml"`.
#include <filesystem>

#include "lab/calibration/calibrate.hpp"
#include "lab/trials/study_input.hpp"

namespace mpsoil::calibration {

// Writes report_dir/material.toml: the tested material as the trial with
// `settings` ran it, and [calibrated]: the test, scheme, spacing, dimension
// and input, then the entries of `calibrated`. False when the test has no
// such material.
bool write_material_toml(const std::filesystem::path& report_dir, const trials::StudyInput& input,
                         const std::vector<trials::Setting>& settings, toml::table calibrated);

// Writes report_dir/material.toml (atomically; recorded in the run folder's
// manifest) for the best trial of `out`; nothing when there is none.
void write_calibrated_material(const std::filesystem::path& report_dir, const trials::StudyInput& input,
                               const CalibrationSpec& spec, const CalibrationOutcome& out);

}  // namespace mpsoil::calibration
