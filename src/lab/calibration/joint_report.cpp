#include "lab/calibration/joint_report.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "lab/calibration/calibrated_material.hpp"
#include "lab/trials/trial_plot.hpp"
#include "output/atomic_file.hpp"
#include "output/html_report.hpp"

namespace mpsoil::calibration {

namespace {

using Eigen::Index;

// Correlations above this say the data fix a combination, not each.
constexpr double kStrongCorrelation = 0.95;

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

std::string interval_text(const FreeParameter& p, double lo, double hi) {
  const bool at_bounds = lo <= p.lower * (1 + 1e-9) && hi >= p.upper * (1 - 1e-9);
  return fmt::format("{} ... {}{}", format_parameter(p, lo), format_parameter(p, hi),
                     at_bounds ? " (the bounds)" : "");
}

// One target at the fit: its trial, what that gave, the RMS residual and
// d ln(result) / d ln(parameter) for every free parameter (for a curve, the
// RMS change of its points relative to its peak), from the sensitivities.
struct TargetAtFit {
  const trials::TrialResult* run = nullptr;
  std::size_t group = 0;
  std::optional<double> simulated;
  double rms_residual = 0;
  std::vector<double> elasticity;
};

std::vector<TargetAtFit> targets_at_fit(const CalibrationSpec& spec, const JointOutcome& out) {
  const std::vector<trials::TrialResult>& runs = out.trials[static_cast<std::size_t>(out.best)];
  std::vector<TargetAtFit> at(spec.targets.size());
  for (std::size_t g = 0; g < out.groups.size(); ++g)
    for (int t : out.groups[g].targets) at[static_cast<std::size_t>(t)].group = g;
  Index row = 0;  // the target's first residual
  for (std::size_t t = 0; t < spec.targets.size(); ++t) {
    const JointTarget& target = spec.targets[t];
    TargetAtFit& a = at[t];
    a.run = &runs[a.group];
    a.simulated = simulated_value(target, *a.run);
    const int m = target.residual_count();
    a.rms_residual = std::sqrt(out.fit.residuals.segment(row, m).squaredNorm() / m);
    const double back = target.uncertainty / std::sqrt(target.weight);  // residual -> result units
    double peak = 0;
    for (const auto& [e, stress] : target.curve) peak = std::max(peak, std::abs(stress));
    for (std::size_t k = 0; k < spec.free.size(); ++k) {
      const FreeParameter& p = spec.free[k];
      const double per_log = p.log_scale ? 1.0 : joint_coordinate(p, out.fitted[k]);
      const auto column = out.fit.jacobian.col(static_cast<Index>(k)).segment(row, m);
      const double sim = a.simulated.value_or(0.0);
      a.elasticity.push_back(target.result ? column[0] * back * per_log / (sim != 0 ? sim : target.value)
                                           : column.norm() * back * std::abs(per_log) / std::sqrt(m) / peak);
    }
    row += m;
  }
  return at;
}

std::string null_direction_text(const CalibrationSpec& spec, const Eigen::VectorXd& d) {
  std::string text;
  for (Index k = 0; k < d.size(); ++k) {
    if (std::abs(d[k]) < 0.05) continue;
    const FreeParameter& p = spec.free[static_cast<std::size_t>(k)];
    text += fmt::format("{}{:+.2f} {}{}", text.empty() ? "" : " ", d[k], p.log_scale ? "ln " : "", p.name);
  }
  return text;
}

}  // namespace

std::string fitted_parameter_text(const CalibrationSpec& spec, const JointOutcome& out, std::size_t k) {
  const FreeParameter& p = spec.free[k];
  return fmt::format("{} = {} [{}] ({})", p.name, format_parameter(p, out.fitted[k]),
                     interval_text(p, out.lower_95[k], out.upper_95[k]),
                     to_string(out.statistics.params[k].determination));
}

std::vector<std::string> undetermined_notes(const CalibrationSpec& spec, const JointOutcome& out) {
  std::vector<std::string> notes;
  double strongest = 0;
  for (const ParameterStatistics& s : out.statistics.params) strongest = std::max(strongest, s.sensitivity);
  for (std::size_t k = 0; k < spec.free.size(); ++k) {
    const FreeParameter& p = spec.free[k];
    const ParameterStatistics& s = out.statistics.params[k];
    const std::string add = p.identified_by.empty() ? "" : "; add " + p.identified_by;
    if (s.determination == Determination::NotDetermined)
      notes.push_back(fmt::format("{}: not determined by these tests ({}){}", p.name,
                                  s.sensitivity <= 1e-5 * strongest ? "no target responds to it"
                                  : s.unseen_share > 0.5
                                      ? "with the others adjusted, it can move without changing any result"
                                      : "its 95 % interval spans more than a factor 3",
                                  add));
    else if (s.determination == Determination::Weak)
      notes.push_back(fmt::format("{}: only weakly determined (95 % interval {}){}", p.name,
                                  interval_text(p, out.lower_95[k], out.upper_95[k]), add));
  }
  const Eigen::MatrixXd& c = out.statistics.correlation;
  for (Index i = 0; i < c.rows(); ++i)
    for (Index k = i + 1; k < c.cols(); ++k)
      if (std::isfinite(c(i, k)) && std::abs(c(i, k)) > kStrongCorrelation)
        notes.push_back(
            fmt::format("{} and {} are correlated (rho = {:+.3f}): these tests fix a combination "
                        "of the two better than either",
                        spec.free[static_cast<std::size_t>(i)].name,
                        spec.free[static_cast<std::size_t>(k)].name, c(i, k)));
  return notes;
}

void write_joint_report(const std::filesystem::path& dir, const std::filesystem::path& study_dir,
                        const trials::StudyInput& input, const CalibrationSpec& spec, const JointOutcome& out,
                        const ReportContext& ctx) {
  const std::size_t n = spec.free.size();
  const std::vector<trials::TrialResult>& best_runs = out.trials[static_cast<std::size_t>(out.best)];
  const std::vector<TargetAtFit> at = targets_at_fit(spec, out);
  const FitStatistics& st = out.statistics;
  const std::vector<std::string> notes = undetermined_notes(spec, out);
  const std::string step_unit = "in ln x for a log-scale parameter, else a share of its bounds' width";

  // JSON
  nlohmann::json j;
  j["input"] = ctx.input_name;
  j["mode"] = "joint";
  j["method"] =
      "Levenberg-Marquardt on the weighted sum of squares, forward-difference sensitivities at the start "
      "and at the fit, Broyden updates between";
  j["converged"] = out.converged;
  j["message"] = out.message;
  for (const trials::Setting& e : spec.extra_settings) j["for"][e.path] = e.value;
  for (std::size_t k = 0; k < n; ++k) {
    const FreeParameter& p = spec.free[k];
    const ParameterStatistics& s = st.params[k];
    j["free"].push_back(
        {{"name", p.name}, {"lower", p.lower}, {"upper", p.upper}, {"log_scale", p.log_scale}});
    j["fitted"][p.name] = out.fitted[k];
    j["interval_95"][p.name] = {out.lower_95[k], out.upper_95[k]};
    j["determination"][p.name] = to_string(s.determination);
    j["standard_error"][p.name] = s.standard_error;
    j["unseen_share"][p.name] = s.unseen_share;
  }
  j["correlation"] = nlohmann::json::array();
  for (Index i = 0; i < st.correlation.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Index k = 0; k < st.correlation.cols(); ++k) row.push_back(finite_or_null(st.correlation(i, k)));
    j["correlation"].push_back(row);
  }
  for (const Eigen::VectorXd& d : st.null_directions)
    j["null_directions"].push_back(std::vector<double>(d.data(), d.data() + d.size()));
  for (std::size_t i = 0; i < st.determined_directions.size(); ++i) {
    const Eigen::VectorXd& d = st.determined_directions[i];
    j["determined_combinations"].push_back({{"direction", std::vector<double>(d.data(), d.data() + d.size())},
                                            {"half_width_95", st.determined_half_width_95[i]}});
  }
  j["notes"] = notes;
  j["chi_square"] = st.chi_square;
  j["reduced_chi_square"] = st.reduced_chi_square;
  j["covariance_scale"] = st.scale;
  j["finite_differences"] = {
      {"step", spec.difference_step},
      {"steps", out.fit.jacobian_steps},
      {"at_fit", out.fit.jacobian_at_best},
      {"evaluations", out.fit.jacobian_evaluations},
      {"simulations", out.fit.jacobian_evaluations * static_cast<int>(out.groups.size())}};
  for (std::size_t t = 0; t < spec.targets.size(); ++t) {
    const JointTarget& target = spec.targets[t];
    nlohmann::json tj{{"name", target.name},
                      {"uncertainty", target.uncertainty},
                      {"weight", target.weight},
                      {"trial", at[t].run->index}};
    for (const trials::Setting& s : target.settings) tj["set"][s.path] = s.value;
    if (target.result) {
      tj["result"] = target.result->key;
      tj["value"] = target.value;
      tj["simulated"] = at[t].simulated ? nlohmann::json(*at[t].simulated) : nlohmann::json(nullptr);
    } else {
      tj["curve"] = target.curve_file;
      tj["points"] = target.curve.size();
    }
    tj["rms_residual"] = at[t].rms_residual;
    for (std::size_t k = 0; k < n; ++k) tj["elasticity"][spec.free[k].name] = at[t].elasticity[k];
    j["targets"].push_back(tj);
  }
  for (std::size_t e = 0; e < out.values.size(); ++e) {
    nlohmann::json ej{{"values", out.values[e]}};
    for (const trials::TrialResult& r : out.trials[e]) ej["trials"].push_back(r.index);
    j["evaluations"].push_back(ej);
  }
  j["best_evaluation"] = out.best;
  j["simulations"] = out.simulations();
  add_context_json(j, ctx);
  write_file_atomic(dir / "calibration.json", j.dump(2) + "\n");

  // Markdown
  std::string md = fmt::format("# Joint calibration: {}\n\n", ctx.input_name);
  md += fmt::format("- test: {}, {}-D, l0 = {:g} mm, scheme {}\n", spec.test->title, ctx.dimension,
                    ctx.particle_spacing * 1e3, ctx.scheme);
  md += settings_and_free_markdown(spec);
  md += fmt::format(
      "- method: Levenberg-Marquardt on sum weight (simulated - measured)^2 / uncertainty^2; sensitivities "
      "by "
      "forward differences (step {:g}, {}) at the start and {} the fit, Broyden updates between\n",
      spec.difference_step, step_unit, out.fit.jacobian_at_best ? "at" : "(budget spent) not at");
  md += fmt::format(
      "- cost: {} evaluations x {} simulation(s) = {} simulations, {} of them for the "
      "sensitivities; {} run, {} from the journal; {:.1f} s\n\n",
      out.values.size(), out.groups.size(), out.simulations(),
      out.fit.jacobian_evaluations * static_cast<int>(out.groups.size()), ctx.trials_run, ctx.trials_reused,
      ctx.wall_seconds);
  md += fmt::format("{}: {}.\n\n", out.converged ? "**Converged**" : "**Not converged**", out.message);

  md +=
      "## Targets at the fit\n\n| target | settings | measured | ± | weight | fitted model | residual [σ, "
      "RMS] | "
      "trial |\n|---|---|---|---|---|---|---|---|\n";
  for (std::size_t t = 0; t < spec.targets.size(); ++t) {
    const JointTarget& target = spec.targets[t];
    const std::optional<double>& sim = at[t].simulated;
    md += fmt::format(
        "| {} | {} | {} | {} | {:g} | {} | {:.2f} | {} |\n", target.name, out.groups[at[t].group].label,
        target.result ? target.shown(target.value)
                      : fmt::format("curve {} ({} points)", target.curve_file, target.curve.size()),
        target.shown(target.uncertainty), target.weight,
        target.result ? (sim ? target.shown(*sim) : "-") : "see fit.svg", at[t].rms_residual,
        at[t].run->index);
  }
  md += fmt::format(
      "\nchi² = {:.3g} over {} residuals and {} parameters (reduced {:.3g}); the intervals use the "
      "covariance "
      "(JᵀJ)⁻¹ × {:.3g} (the reduced chi² when above 1: data that scatter more than their uncertainties "
      "widen "
      "them; never narrowed below the stated uncertainties).\n\n",
      st.chi_square, st.residuals, st.parameters, st.reduced_chi_square, st.scale);

  md +=
      "## Fitted parameters\n\n| parameter | fitted | 95 % interval | standard error | determination |\n"
      "|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < n; ++k) {
    const FreeParameter& p = spec.free[k];
    const ParameterStatistics& s = st.params[k];
    md += fmt::format("| {} | {} | {} | {} | {} |\n", p.name, format_parameter(p, out.fitted[k]),
                      interval_text(p, out.lower_95[k], out.upper_95[k]),
                      fmt::format("{:.3g}{}", s.standard_error, p.log_scale ? " (in ln)" : ""),
                      to_string(s.determination));
  }
  md +=
      "\nDetermined: the 95 % interval within a factor 1.25 (±25 % for a linear parameter); weakly: within a "
      "factor 3; otherwise not determined.\n\n";
  if (!notes.empty()) {
    md += "### What these tests do not determine\n\n";
    for (const std::string& note : notes) md += "- " + note + "\n";
    for (const Eigen::VectorXd& d : st.null_directions)
      md += fmt::format("- moving along {} changes no result (only the bounds limit it)\n",
                        null_direction_text(spec, d));
    for (std::size_t i = 0; i < st.determined_directions.size(); ++i)
      md +=
          fmt::format("- the tests do fix the combination {} (to ± {:.3g} at 95 %)\n",
                      null_direction_text(spec, st.determined_directions[i]), st.determined_half_width_95[i]);
    md += "\n";
  }

  md += "## Correlation (of the fit's coordinates: ln of log-scale parameters)\n\n|  |";
  for (const FreeParameter& p : spec.free) md += fmt::format(" {} |", p.name);
  md += "\n|---|";
  for (std::size_t k = 0; k < n; ++k) md += "---|";
  md += "\n";
  for (std::size_t i = 0; i < n; ++i) {
    md += fmt::format("| {} |", spec.free[i].name);
    for (std::size_t k = 0; k < n; ++k) {
      const double c = st.correlation(static_cast<Index>(i), static_cast<Index>(k));
      md += std::isfinite(c) ? fmt::format(" {:+.3f} |", c) : " - |";
    }
    md += "\n";
  }

  md +=
      "\n## Sensitivities at the fit: d ln(result) / d ln(parameter)\n\n(For a curve: the RMS change of its "
      "points as a share of its peak.)\n\n| target |";
  for (const FreeParameter& p : spec.free) md += fmt::format(" {} |", p.name);
  md += "\n|---|";
  for (std::size_t k = 0; k < n; ++k) md += "---|";
  md += "\n";
  for (std::size_t t = 0; t < spec.targets.size(); ++t) {
    md += fmt::format("| {} |", spec.targets[t].name);
    for (std::size_t k = 0; k < n; ++k) md += fmt::format(" {:+.3g} |", at[t].elasticity[k]);
    md += "\n";
  }
  md += fmt::format("\nFinite-difference steps at the fit: {}.\n\n", fmt::join(out.fit.jacobian_steps, ", "));

  md += "## Evaluations\n\n| # |";
  for (const FreeParameter& p : spec.free) md += fmt::format(" {} |", p.name);
  md += " trials |\n|---|";
  for (std::size_t k = 0; k < n; ++k) md += "---|";
  md += "---|\n";
  for (std::size_t e = 0; e < out.values.size(); ++e) {
    md += fmt::format("| {}{} |", e + 1, static_cast<int>(e) == out.best ? " *" : "");
    for (std::size_t k = 0; k < n; ++k)
      md += fmt::format(" {} |", format_parameter(spec.free[k], out.values[e][k]));
    std::string ids;
    for (const trials::TrialResult& r : out.trials[e])
      ids += fmt::format("{}{}", ids.empty() ? "" : ", ", r.index);
    md += fmt::format(" {} |\n", ids);
  }
  md += "\n![the fitted model against the measurements](fit.svg)\n";
  write_file_atomic(dir / "calibration.md", md);

  // Plot: the fitted model's curve of every group against the measured curves and results.
  trials::CurvePlot plot{.curve = spec.test->curve,
                         .title = "joint calibration: the fitted model against the measurements",
                         .dimension = ctx.dimension};
  for (const RunGroup& g : out.groups) plot.labels.push_back("fitted, " + g.label);
  for (std::size_t t = 0; t < spec.targets.size(); ++t) {
    const JointTarget& target = spec.targets[t];
    if (!target.result) {
      plot.references.push_back(PlotSeries{.label = target.name + " (measured)",
                                           .points = target.curve,
                                           .color = plot_color(static_cast<int>(t) + 2),
                                           .markers = true,
                                           .line = false});
    } else if (target.result->key == std::string("qu_Pa")) {
      const std::optional<double> eps = at[t].run->result("strain_at_qu");
      plot.markers.push_back(PlotMarker{.x = eps.value_or(0.0), .y = target.value, .label = target.name});
    }
  }
  write_file_atomic(dir / "fit.svg", trials::trial_curves_svg(plot, best_runs, study_dir));
  write_html_report(dir, "calibration", md);

  // The material, with how it was fitted.
  toml::table calibrated;
  calibrated.insert("mode", "joint");
  calibrated.insert("converged", out.converged);
  toml::table fitted;
  for (std::size_t k = 0; k < n; ++k) {
    toml::table f;
    f.insert("value", out.fitted[k]);
    f.insert("interval_95", toml::array{out.lower_95[k], out.upper_95[k]});
    f.insert("determination", to_string(st.params[k].determination));
    fitted.insert(spec.free[k].name, std::move(f));
  }
  calibrated.insert("fitted", std::move(fitted));
  toml::array targets;
  for (const JointTarget& target : spec.targets) targets.push_back(target.name + ": " + target.describe());
  calibrated.insert("targets", std::move(targets));
  calibrated.insert("reduced_chi_square", st.reduced_chi_square);
  calibrated.insert("simulations", out.simulations());
  write_material_toml(dir, input, best_runs.front().request.settings, std::move(calibrated));
}

}  // namespace mpsoil::calibration
