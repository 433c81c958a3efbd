// `mpsoil calibrate`: back-calculates soil parameters from a target
// strength, strength and failure strain, or a measured curve (issue 5);
// with [calibrate.for_each], once per value (the paper's Table 3).
#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "app/commands.hpp"
#include "app/study_setup.hpp"
#include "core/stopwatch.hpp"
#include "lab/calibration/calibrate.hpp"
#include "lab/calibration/calibrated_material.hpp"
#include "lab/calibration/calibration_report.hpp"
#include "lab/calibration/calibration_spec.hpp"
#include "lab/calibration/joint_calibration.hpp"
#include "lab/calibration/joint_report.hpp"
#include "output/atomic_file.hpp"

namespace mpsoil::app {

namespace cal = mpsoil::calibration;
namespace fs = std::filesystem;

namespace {

// The free parameters' values in a test (the start of an NLopt search).
std::vector<double> base_values(const cal::CalibrationSpec& spec, const lab::LabCase& c) {
  std::vector<double> v;
  const MaterialSpec* soil = nullptr;
  for (const MaterialSpec& m : c.scenario.materials)
    if (m.name == c.material) soil = &m;
  for (const cal::FreeParameter& p : spec.free) {
    // The middle of the bounds when the soil has no such value.
    double x = p.log_scale ? std::sqrt(p.lower * p.upper) : 0.5 * (p.lower + p.upper);
    if (soil && p.name == "density")
      x = soil->density;
    else if (soil && soil->model_params.has(p.name))
      x = soil->model_params.real(p.name);
    v.push_back(x);
  }
  return v;
}

void check_bounds_make_valid_tests(const trials::StudyInput& input, const cal::CalibrationSpec& spec) {
  for (const bool upper : {false, true}) {
    std::vector<double> x;
    for (const cal::FreeParameter& p : spec.free) x.push_back(upper ? p.upper : p.lower);
    try {
      if (spec.joint())
        for (const cal::RunGroup& g : cal::run_groups(spec.targets))
          (void)input.load_test(cal::joint_trial_settings(spec, g, x));
      else
        (void)input.load_test(cal::trial_settings(spec, x));
    } catch (const InputError& e) {
      throw InputError(
          fmt::format("[calibrate]: the {} bounds{} do not make a valid {}: {}", upper ? "upper" : "lower",
                      spec.extra_settings.empty()
                          ? std::string()
                          : " with " + spec.extra_settings[0].path + " = " + spec.extra_settings[0].value,
                      input.test->title, e.what()));
    }
  }
}

std::string fitted_text(const cal::CalibrationSpec& spec, const cal::CalibrationOutcome& out) {
  std::string fitted;
  for (std::size_t k = 0; k < spec.free.size(); ++k)
    fitted += fmt::format("{}{} = {}", k ? ", " : "", spec.free[k].name,
                          cal::format_parameter(spec.free[k], out.values[out.best][k]));
  return fitted;
}

// " [uct.particle_spacing = 0.002]": the for_each value of a calibration, if any.
std::string free_names(const std::vector<cal::FreeParameter>& free) {
  std::string names;
  for (const cal::FreeParameter& f : free) names += (names.empty() ? "" : ", ") + f.name;
  return names;
}

std::string for_each_text(const cal::CalibrationSpec& spec) {
  return spec.extra_settings.empty()
             ? std::string()
             : fmt::format(" [{} = {}]", spec.extra_settings[0].path, spec.extra_settings[0].value);
}

// The console's account of a joint fit: the fitted values with their
// intervals, and a warning for every parameter the data leave open.
void print_joint_outcome(const cal::CalibrationSpec& spec, const cal::JointOutcome& out,
                         const fs::path& report_dir) {
  std::FILE* stream = out.converged ? stdout : stderr;
  const std::string where = for_each_text(spec);
  fmt::print(stream, "{} jointly{} ({} simulations; {}):\n", out.converged ? "calibrated" : "not calibrated",
             where, out.simulations(), out.message);
  for (std::size_t k = 0; k < spec.free.size(); ++k)
    fmt::print(stream, "  {}\n", cal::fitted_parameter_text(spec, out, k));
  std::fflush(stdout);  // the warnings after the values they are about
  for (const std::string& note : cal::undetermined_notes(spec, out))
    fmt::print(stderr, "warning: {}\n", note);
  fmt::print(stream, "report {}, material {}\n", (report_dir / "calibration.md").string(),
             (report_dir / "material.toml").string());
}

// A folder name for one for_each value: "particle_spacing_0.002".
std::string value_folder(const sweep::SweepAxis& axis, const std::string& value) {
  std::string name = axis.key + "_" + value;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '_') c = '_';
  return name;
}

}  // namespace

int calibrate_command(const StudyOptions& opt) {
  return run_study([&] {
    const auto t0 = Clock::now();
    const trials::MpiWorld& world = trials::MpiWorld::get();
    const trials::StudyInput input =
        trials::read_study_input(opt.input.path, opt.input.overrides, "calibrate");
    const cal::CalibrationSpec common = cal::read_calibration_spec(input);
    // One calibration per for_each value (or just one), all checked first.
    std::vector<cal::CalibrationSpec> specs;
    if (common.for_each)
      for (const std::string& value : common.for_each->values) {
        cal::CalibrationSpec s = common;
        s.extra_settings = {{common.for_each->path, value}};
        specs.push_back(std::move(s));
      }
    else
      specs.push_back(common);
    for (const cal::CalibrationSpec& s : specs) check_bounds_make_valid_tests(input, s);

    Study study = open_study(opt, input, world);
    if (!world.leader()) {
      study.executor->serve();
      return kExitSuccess;
    }
    if (!opt.quiet) {
      fmt::print(
          "mpsoil calibrate: {} free ({}), {}{}{} -> {}\n", common.free.size(), free_names(common.free),
          common.joint()     ? fmt::format("{} targets, jointly", common.targets.size())
          : common.target_qu ? fmt::format("target q_u = {:.2f} kPa", *common.target_qu / 1e3)
                             : fmt::format("target curve {}", common.target_curve_file),
          common.for_each ? fmt::format(", for each of {} values of {}", specs.size(), common.for_each->key)
                          : std::string(),
          world.size() > 1 ? fmt::format(", {} MPI ranks", world.size()) : std::string(), study.dir.string());
    }
    const cal::CalibrationSpec* current = nullptr;
    study.executor->on_result = [&](const trials::TrialResult& r, bool reused) {
      if (opt.on_trial) opt.on_trial(r, reused);
      if (opt.quiet) return;
      std::string values;
      for (const trials::Setting& s : r.request.settings) {
        for (const trials::Setting& e : current->extra_settings)
          if (s.path == e.path) values += fmt::format(" [{} = {}]", e.path, e.value);
        for (const cal::FreeParameter& p : current->free)
          if (s.path == p.setting_path())
            values += fmt::format(" {} = {}", p.name, cal::format_parameter(p, std::stod(s.value)));
      }
      const std::string err =
          current->target_qu && cal::has_strength(r)
              ? fmt::format(" ({:+.2f} %)", 100 * (*cal::trial_qu(r) / *current->target_qu - 1))
              : std::string();
      print_trial_line(*input.test, r, reused, values, err);
    };

    bool all_converged = true;
    nlohmann::json summary = nlohmann::json::array();
    std::string summary_md;
    for (const cal::CalibrationSpec& spec : specs) {
      current = &spec;
      // The start: the soil's own values (with this calibration's for_each value).
      const std::vector<double> start = base_values(spec, input.load_test(spec.extra_settings));
      const lab::LabCase base = input.load_test(cal::trial_settings(spec, start));
      const int run_before = study.executor->trials_run(), reused_before = study.executor->trials_reused();
      const auto t_spec = Clock::now();
      const fs::path report_dir =
          spec.for_each ? study.dir / value_folder(*spec.for_each, spec.extra_settings[0].value) : study.dir;
      const auto context = [&] {
        return cal::ReportContext{
            .input_name =
                input.file ? input.file->string() : fmt::format("the built-in {}", input.test->default_name),
            .dimension = base.scenario.dimension,
            .particle_spacing = base.scenario.spacing,
            .scheme = base.scenario.scheme,
            .trials_run = study.executor->trials_run() - run_before,
            .trials_reused = study.executor->trials_reused() - reused_before,
            .wall_seconds = seconds_since(t_spec)};
      };
      if (spec.joint()) {
        const cal::JointOutcome out = cal::calibrate_jointly(spec, start, *study.executor, study.dir);
        fs::create_directories(report_dir);
        cal::write_joint_report(report_dir, study.dir, input, spec, out, context());
        all_converged = all_converged && out.converged;
        print_joint_outcome(spec, out, report_dir);
        if (spec.for_each) {
          nlohmann::json row{{"value", spec.extra_settings[0].value},
                             {"converged", out.converged},
                             {"trials", out.simulations()},
                             {"report", fs::relative(report_dir, study.dir).string()}};
          std::string fitted;
          for (std::size_t k = 0; k < spec.free.size(); ++k) {
            row["fitted"][spec.free[k].name] = out.fitted[k];
            row["interval_95"][spec.free[k].name] = {out.lower_95[k], out.upper_95[k]};
            fitted += (k ? "; " : "") + cal::fitted_parameter_text(spec, out, k);
          }
          summary.push_back(row);
          summary_md += fmt::format("| {} | {} | - | - | {} | [report]({}/calibration.md) |\n",
                                    spec.extra_settings[0].value, fitted, out.converged ? "yes" : "no",
                                    fs::relative(report_dir, study.dir).string());
        }
        continue;
      }
      const cal::CalibrationOutcome out = cal::calibrate(spec, start, *study.executor, study.dir);
      fs::create_directories(report_dir);
      cal::write_calibration_report(report_dir, study.dir, spec, out, context());
      cal::write_calibrated_material(report_dir, input, spec, out);
      all_converged = all_converged && out.converged;
      const std::string where = for_each_text(spec);
      if (out.best < 0) {
        fmt::print(stderr, "calibration{} ended without any trial: {}\n", where, out.message);
        continue;
      }
      const trials::TrialResult& b = out.trials[out.best];
      const std::string qu = cal::trial_qu(b) ? fmt::format("q_u = {:.2f} kPa", *cal::trial_qu(b) / 1e3)
                                              : std::string("no strength");
      if (out.converged)
        fmt::print("calibrated{}: {} ({}, trial {}; {} trials) -> {}, material {}\n", where,
                   fitted_text(spec, out), qu, b.index, out.trials.size(),
                   (report_dir / "calibration.md").string(), (report_dir / "material.toml").string());
      else
        fmt::print(stderr, "not calibrated{}: {}\nclosest trial {}: {} ({}); report: {}\n", where,
                   out.message, b.index, fitted_text(spec, out), qu,
                   (report_dir / "calibration.md").string());
      if (spec.for_each) {
        nlohmann::json row{{"value", spec.extra_settings[0].value},
                           {"converged", out.converged},
                           {"trials", out.trials.size()},
                           {"report", fs::relative(report_dir, study.dir).string()}};
        for (std::size_t k = 0; k < spec.free.size(); ++k)
          row["fitted"][spec.free[k].name] = out.values[out.best][k];
        row["qu_Pa"] = cal::trial_qu(b) ? nlohmann::json(*cal::trial_qu(b)) : nlohmann::json(nullptr);
        row["strain_at_qu"] =
            cal::trial_eps_f(b) ? nlohmann::json(*cal::trial_eps_f(b)) : nlohmann::json(nullptr);
        summary.push_back(row);
        summary_md += fmt::format(
            "| {} | {} | {} | {} | {} | [report]({}/calibration.md) |\n", spec.extra_settings[0].value,
            fitted_text(spec, out), cal::trial_qu(b) ? fmt::format("{:.2f}", *cal::trial_qu(b) / 1e3) : "-",
            cal::trial_eps_f(b) ? fmt::format("{:.2f}", 100 * *cal::trial_eps_f(b)) : "-",
            out.converged ? "yes" : "no", fs::relative(report_dir, study.dir).string());
      }
    }
    study.executor->stop_workers();
    const double wall = seconds_since(t0);
    if (common.for_each) {
      const nlohmann::json j{{"for_each", common.for_each->key},
                             {"calibrations", summary},
                             {"trials_run", study.executor->trials_run()},
                             {"trials_reused", study.executor->trials_reused()},
                             {"wall_time_s", wall}};
      write_file_atomic(study.dir / "summary.json", j.dump(2) + "\n");
      write_file_atomic(
          study.dir / "summary.md",
          fmt::format("# Calibration for each {}\n\n| {} | fitted | q_u [kPa] | eps_f [%] | converged | "
                      "|\n|---|---|---|---|---|---|\n{}\n{} trials run, {} from the journal, {:.1f} s\n",
                      common.for_each->key, common.for_each->key, summary_md, study.executor->trials_run(),
                      study.executor->trials_reused(), wall));
    }
    if (!opt.quiet)
      fmt::print("{} trials run, {} reused from the journal, {:.1f} s\n", study.executor->trials_run(),
                 study.executor->trials_reused(), wall);
    return all_converged ? kExitSuccess : kExitNotConverged;
  });
}

}  // namespace mpsoil::app
