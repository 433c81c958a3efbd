#include "lab/calibration/calibration_report.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "lab/trials/trial_plot.hpp"
#include "output/atomic_file.hpp"
#include "output/html_report.hpp"

namespace mpsoil::calibration {

std::string format_parameter(const FreeParameter& p, double value) {
  const double shown = value * p.unit_scale;
  return p.unit.empty() ? fmt::format("{:.4g}", shown) : fmt::format("{:.5g} {}", shown, p.unit);
}

void add_context_json(nlohmann::json& j, const ReportContext& ctx) {
  j["trials_run"] = ctx.trials_run;
  j["trials_reused"] = ctx.trials_reused;
  j["wall_time_s"] = ctx.wall_seconds;
  j["particle_spacing_m"] = ctx.particle_spacing;
  j["dimension"] = ctx.dimension;
  j["scheme"] = ctx.scheme;
}

std::string settings_and_free_markdown(const CalibrationSpec& spec) {
  std::string md;
  for (const trials::Setting& e : spec.extra_settings) md += fmt::format("- for: {} = {}\n", e.path, e.value);
  for (const FreeParameter& p : spec.free)
    md += fmt::format("- free: {} in [{}, {}]{}\n", p.name, format_parameter(p, p.lower),
                      format_parameter(p, p.upper), p.log_scale ? " (log scale)" : "");
  return md;
}

namespace {

std::string target_text(const CalibrationSpec& spec) {
  if (!spec.target_curve.empty())
    return fmt::format("the curve {} ({} points), RMS gap / peak <= {:g} %", spec.target_curve_file,
                       spec.target_curve.size(), 100 * spec.curve_tolerance);
  std::string t =
      fmt::format("q_u = {:.2f} kPa (within {:g} %)", *spec.target_qu / 1e3, 100 * spec.tolerance);
  if (spec.target_strain)
    t += fmt::format(", eps_f = {:.2f} % (within {:g} %)", 100 * *spec.target_strain,
                     100 * spec.strain_tolerance);
  return t;
}

std::string optional_kpa(const std::optional<double>& v) { return v ? fmt::format("{:.2f}", *v / 1e3) : "-"; }
std::string optional_pct(const std::optional<double>& v) { return v ? fmt::format("{:.2f}", *v * 100) : "-"; }

}  // namespace

void write_calibration_report(const std::filesystem::path& dir, const std::filesystem::path& study_dir,
                              const CalibrationSpec& spec, const CalibrationOutcome& out,
                              const ReportContext& ctx) {
  // JSON
  nlohmann::json j;
  j["input"] = ctx.input_name;
  j["method"] = out.method;
  j["converged"] = out.converged;
  if (!out.message.empty()) j["message"] = out.message;
  j["target"] = {
      {"qu_Pa", spec.target_qu ? nlohmann::json(*spec.target_qu) : nlohmann::json(nullptr)},
      {"strain_at_qu", spec.target_strain ? nlohmann::json(*spec.target_strain) : nlohmann::json(nullptr)},
      {"curve", spec.target_curve_file},
      {"tolerance", spec.tolerance}};
  if (spec.fixed_yield_stress) j["fixed"]["yield_stress_Pa"] = *spec.fixed_yield_stress;
  for (const trials::Setting& e : spec.extra_settings) j["for"][e.path] = e.value;
  for (const FreeParameter& p : spec.free)
    j["free"].push_back({{"name", p.name}, {"lower", p.lower}, {"upper", p.upper}});
  if (out.best >= 0) {
    j["best_trial"] = out.trials[out.best].index;
    for (std::size_t k = 0; k < spec.free.size(); ++k)
      j["fitted"][spec.free[k].name] = out.values[out.best][k];
    j["best"] = trials::to_json(out.trials[out.best]);
  }
  j["trials"] = nlohmann::json::array();
  for (const auto& t : out.trials) j["trials"].push_back(trials::to_json(t));
  add_context_json(j, ctx);
  write_file_atomic(dir / "calibration.json", j.dump(2) + "\n");

  // Markdown
  std::string md = fmt::format("# Calibration: {}\n\n", ctx.input_name);
  md += fmt::format("- target: {}\n", target_text(spec));
  md += fmt::format("- UCT: {}-D, l0 = {:g} mm, scheme {}\n", ctx.dimension, ctx.particle_spacing * 1e3,
                    ctx.scheme);
  if (spec.fixed_yield_stress)
    md += fmt::format("- fixed: yield_stress = {:.2f} kPa\n", *spec.fixed_yield_stress / 1e3);
  md += settings_and_free_markdown(spec);
  md += fmt::format("- method: {}\n", out.method);
  md += fmt::format("- trials: {} run, {} reused from the journal; {:.1f} s\n\n", ctx.trials_run,
                    ctx.trials_reused, ctx.wall_seconds);
  if (out.best >= 0) {
    const auto& b = out.trials[out.best];
    md += out.converged ? "**Converged** (trial " : "**Not converged**: closest trial (trial ";
    md += fmt::format("{}): ", b.index);
    for (std::size_t k = 0; k < spec.free.size(); ++k)
      md += fmt::format("{}{} = {}", k ? ", " : "", spec.free[k].name,
                        format_parameter(spec.free[k], out.values[out.best][k]));
    md += fmt::format(" -> q_u = {} kPa at eps = {} %\n\n", optional_kpa(trial_qu(b)),
                      optional_pct(trial_eps_f(b)));
  }
  if (!out.message.empty()) md += fmt::format("{}\n\n", out.message);
  md += "| trial |";
  for (const FreeParameter& p : spec.free) md += fmt::format(" {} |", p.name);
  md += " status | q_u [kPa] | q_u / target - 1 [%] | eps_f [%] | wall [s] |\n|---|";
  for (std::size_t k = 0; k < spec.free.size(); ++k) md += "---|";
  md += "---|---|---|---|---|\n";
  for (std::size_t i = 0; i < out.trials.size(); ++i) {
    const auto& t = out.trials[i];
    md += fmt::format("| {}{} |", t.index, static_cast<int>(i) == out.best ? " *" : "");
    for (std::size_t k = 0; k < spec.free.size(); ++k)
      md += fmt::format(" {} |", format_parameter(spec.free[k], out.values[i][k]));
    const std::string err = spec.target_qu && has_strength(t)
                                ? fmt::format("{:+.2f}", 100 * (*trial_qu(t) / *spec.target_qu - 1))
                                : "-";
    md += fmt::format(" {} | {} | {} | {} | {:.1f} |\n", t.status, optional_kpa(trial_qu(t)), err,
                      optional_pct(trial_eps_f(t)), t.wall_seconds);
  }
  md += "\n![every trial's curve against the target](trials.svg)\n";
  write_file_atomic(dir / "calibration.md", md);

  // Plot
  trials::CurvePlot plot{.curve = spec.test->curve,
                         .title = fmt::format("calibration: {} trials", out.trials.size()),
                         .dimension = ctx.dimension,
                         .highlight = out.best};
  for (std::size_t i = 0; i < out.trials.size(); ++i) {
    std::string label = fmt::format("#{}", out.trials[i].index);
    for (std::size_t k = 0; k < spec.free.size(); ++k)
      label += fmt::format("{} {} = {}", k ? "," : "", spec.free[k].name,
                           format_parameter(spec.free[k], out.values[i][k]));
    plot.labels.push_back(label);
  }
  if (!spec.target_curve.empty())
    plot.references.push_back(
        PlotSeries{.label = "target", .points = spec.target_curve, .color = "#2ca02c", .markers = true});
  if (spec.target_qu) {
    double emax = 0.2;
    plot.references.push_back(PlotSeries{.label = "target q_u",
                                         .points = {{0.0, *spec.target_qu}, {emax, *spec.target_qu}},
                                         .color = "#2ca02c",
                                         .dashed = true});
  }
  write_file_atomic(dir / "trials.svg", trials::trial_curves_svg(plot, out.trials, study_dir));
  write_html_report(dir, "calibration", md);  // after the plot it inlines
}

}  // namespace mpsoil::calibration
