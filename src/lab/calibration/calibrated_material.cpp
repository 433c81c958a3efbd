#include "lab/calibration/calibrated_material.hpp"

#include <fmt/format.h>

#include "mpsoil/build_info.hpp"
#include "output/atomic_file.hpp"
#include "output/run_info.hpp"
#include "scenario/material_file.hpp"

namespace mpsoil::calibration {

bool write_material_toml(const std::filesystem::path& report_dir, const trials::StudyInput& input,
                         const std::vector<trials::Setting>& settings, toml::table calibrated) {
  // The soil exactly as the trial ran it: its settings on the base test.
  const lab::LabCase c = input.load_test(settings);
  const MaterialSpec* soil = lab::tested_material(c);
  if (!soil) return false;
  // How it was fitted first, then what the caller adds.
  toml::table how;
  how.insert("test", input.test->name);
  how.insert("scheme", c.scenario.scheme);
  how.insert("particle_spacing", c.scenario.spacing);
  how.insert("dimension", c.scenario.dimension);
  how.insert("input", input.file ? input.file->string() : input.test->default_name);
  for (auto&& [k, node] : calibrated) how.insert(k, std::move(node));
  const std::string header = fmt::format(
      "# The material fitted by `mpsoil calibrate` (mpsoil {}, {}), {}.\n"
      "# Values in SI units. Take it into a scenario with\n"
      "#   [materials.{}]\n#   from = \"{}\"\n"
      "# (keys given there override these); [calibrated] says how it was fitted.\n\n",
      build_info::version, build_info::git_revision, utc_now_iso8601(), soil->name,
      std::filesystem::absolute(report_dir / "material.toml").string());
  write_file_atomic(report_dir / "material.toml", material_file_text(*soil, how, header));
  return true;
}

void write_calibrated_material(const std::filesystem::path& report_dir, const trials::StudyInput& input,
                               const CalibrationSpec& spec, const CalibrationOutcome& out) {
  if (out.best < 0) return;
  const trials::TrialResult& best = out.trials[static_cast<std::size_t>(out.best)];
  toml::table calibrated;
  toml::array fitted;
  for (const FreeParameter& p : spec.free) fitted.push_back(p.name);
  calibrated.insert("fitted", std::move(fitted));
  if (spec.fixed_yield_stress) calibrated.insert("fixed_yield_stress", *spec.fixed_yield_stress);
  if (spec.target_qu) calibrated.insert("target_strength", *spec.target_qu);
  if (spec.target_strain) calibrated.insert("target_failure_strain", *spec.target_strain);
  if (!spec.target_curve_file.empty()) calibrated.insert("target_curve", spec.target_curve_file);
  if (const auto q = trial_qu(best)) {
    calibrated.insert("strength", *q);
    if (spec.target_qu) calibrated.insert("strength_error", *q / *spec.target_qu - 1.0);
  }
  if (const auto e = trial_eps_f(best)) calibrated.insert("failure_strain", *e);
  calibrated.insert("converged", out.converged);
  calibrated.insert("trial", best.index);
  calibrated.insert("trial_dir", best.out_dir);
  write_material_toml(report_dir, input, best.request.settings, std::move(calibrated));
}

}  // namespace mpsoil::calibration
