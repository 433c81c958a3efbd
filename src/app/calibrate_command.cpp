// `mpsoil calibrate`: back-calculates soil parameters from a target
// strength, strength and failure strain, or a measured curve (issue 5).
#include <fmt/format.h>

#include <chrono>

#include "app/commands.hpp"
#include "app/study_setup.hpp"
#include "lab/calibration/calibrate.hpp"
#include "lab/calibration/calibration_report.hpp"
#include "lab/calibration/calibration_spec.hpp"

namespace mpsoil::app {

namespace cal = mpsoil::calibration;

namespace {

// The free parameters' values in the base test (the start of an NLopt search).
std::vector<double> base_values(const cal::CalibrationSpec& spec, const uct::UctCase& c) {
  std::vector<double> v;
  const MaterialSpec* soil = nullptr;
  for (const MaterialSpec& m : c.scenario.materials)
    if (m.name == c.spec.material) soil = &m;
  for (const cal::FreeParameter& p : spec.free) {
    double x = std::sqrt(p.lower * p.upper);  // the middle (log scale) when the soil has no such value
    if (!p.log_scale) x = 0.5 * (p.lower + p.upper);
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
      (void)input.load_test(cal::trial_settings(spec, x));
    } catch (const InputError& e) {
      throw InputError(fmt::format("[calibrate]: the {} bounds do not make a valid UCT: {}",
                                   upper ? "upper" : "lower", e.what()));
    }
  }
}

}  // namespace

int calibrate_command(const StudyOptions& opt) {
  return run_study([&] {
    const auto t0 = std::chrono::steady_clock::now();
    const trials::MpiWorld& world = trials::MpiWorld::get();
    const trials::StudyInput input =
        trials::read_study_input(opt.input.path, opt.input.overrides, "calibrate");
    const cal::CalibrationSpec spec = cal::read_calibration_spec(input);
    check_bounds_make_valid_tests(input, spec);
    const uct::UctCase base =
        input.load_test(cal::trial_settings(spec, base_values(spec, input.load_test({}))));
    Study study = open_study(opt, input, world);
    if (!world.leader()) {
      study.executor->serve();
      return kExitSuccess;
    }
    const bool quiet = opt.quiet;
    if (!quiet) {
      fmt::print("mpsoil calibrate: {} free ({}), {} -> {}\n", spec.free.size(), spec.free[0].name,
                 spec.target_qu ? fmt::format("target q_u = {:.2f} kPa", *spec.target_qu / 1e3)
                                : fmt::format("target curve {}", spec.target_curve_file),
                 study.dir.string());
      if (world.size() > 1) fmt::print("  {} MPI ranks\n", world.size());
    }
    study.executor->on_result = [&](const trials::TrialResult& r, bool reused) {
      if (quiet) return;
      std::string values;
      for (const trials::Setting& s : r.request.settings)
        for (const cal::FreeParameter& p : spec.free)
          if (s.path == p.setting_path())
            values += fmt::format(" {} = {}", p.name, cal::format_parameter(p, std::stod(s.value)));
      const std::string qu =
          r.qu ? fmt::format("q_u = {:.2f} kPa at {:.2f} %", *r.qu / 1e3, 100 * *r.strain_at_qu)
               : std::string("no strength");
      const std::string err = spec.target_qu && r.has_strength()
                                  ? fmt::format(" ({:+.2f} %)", 100 * (*r.qu / *spec.target_qu - 1))
                                  : std::string();
      fmt::print("trial {}{}:{} -> {}{}, {}, {:.1f} s\n", r.index, reused ? " (from the journal)" : "",
                 values, qu, err, r.status, r.wall_seconds);
      std::fflush(stdout);
    };
    const cal::CalibrationOutcome out =
        cal::calibrate(spec, base_values(spec, base), *study.executor, study.dir);
    study.executor->stop_workers();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cal::write_calibration_report(
        study.dir, spec, out,
        cal::ReportContext{
            .input_name = input.file ? input.file->string() : std::string("the built-in paper UCT"),
            .dimension = base.spec.dimension,
            .particle_spacing = base.spec.spacing,
            .scheme = base.scenario.scheme == Scheme::Consistent ? "consistent" : "classic",
            .trials_run = study.executor->trials_run(),
            .trials_reused = study.executor->trials_reused(),
            .wall_seconds = wall});
    if (out.best < 0) {
      fmt::print(stderr, "calibration ended without any trial: {}\n", out.message);
      return kExitNotConverged;
    }
    std::string fitted;
    for (std::size_t k = 0; k < spec.free.size(); ++k)
      fitted += fmt::format("{}{} = {}", k ? ", " : "", spec.free[k].name,
                            cal::format_parameter(spec.free[k], out.values[out.best][k]));
    const trials::TrialResult& b = out.trials[out.best];
    const std::string qu = b.qu ? fmt::format("q_u = {:.2f} kPa", *b.qu / 1e3) : std::string("no strength");
    if (out.converged) {
      fmt::print("calibrated: {} ({}, trial {}; {} trials run, {} reused, {:.1f} s) -> {}\n", fitted, qu,
                 b.index, study.executor->trials_run(), study.executor->trials_reused(), wall,
                 (study.dir / "calibration.md").string());
      return kExitSuccess;
    }
    fmt::print(stderr, "not calibrated: {}\nclosest trial {}: {} ({}); report: {}\n", out.message, b.index,
               fitted, qu, (study.dir / "calibration.md").string());
    return kExitNotConverged;
  });
}

}  // namespace mpsoil::app
