// `mpsoil check`: validate a scenario and show what a run would use, without
// running it: resolved values (defaults marked), particles per body, the MPS
// lattice constants and an estimate of the memory.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "app/load_input.hpp"
#include "app/memory_estimate.hpp"
#include "app/resource_check.hpp"
#include "app/run_setup.hpp"
#include "geometry/nozzle.hpp"
#include "lab/calibration/calibration_spec.hpp"
#include "lab/sweep/sweep_spec.hpp"
#include "mps/lattice.hpp"
#include "setup/particle_setup.hpp"

namespace mpsoil::app {

namespace {

// with_origin: where each given value came from (the line of the scenario
// or of a material file); values without a line come from a preset or were
// generated (a UCT's soil).
void print_values(const std::string& title, const params::ParamValues& v, int indent,
                  bool with_origin = false) {
  if (!title.empty()) fmt::print("{:{}}{}\n", "", indent, title);
  std::size_t width = 0;
  for (const auto& k : v.keys()) width = std::max(width, k.size());
  for (const auto& k : v.keys()) {
    const auto* spec = v.schema()->find(k);
    std::string origin = v.is_default(k) ? "   (default)" : "";
    if (with_origin && !v.is_default(k) && v.where(k).line > 0) origin = "   (" + v.where(k).str() + ")";
    fmt::print("{:{}}  {:<{}} = {}{}\n", "", indent, k, width, params::format_value(*spec, v.get(k)), origin);
  }
}

// A calibration or study file: check its [calibrate] / [sweep] table too,
// with every point it will run, and say what it would do.
void check_lab_tables(const ScenarioInput& input) {
  if (!input.path || !is_uct_file(*input.path)) return;
  for (const char* lab : lab::kStudyTables) {
    const trials::StudyInput study = trials::read_study_input(input.path, input.overrides, lab);
    if (study.lab_table().empty()) continue;
    if (std::string(lab) == "calibrate") {
      const calibration::CalibrationSpec c = calibration::read_calibration_spec(study);
      std::string free;
      for (const auto& f : c.free) free += fmt::format(" {} in [{:g}, {:g}]", f.name, f.lower, f.upper);
      std::string target =
          c.target_qu ? fmt::format("q_u = {:g} kPa", *c.target_qu / 1e3) : c.target_curve_file;
      if (c.joint()) {
        target = fmt::format("{} jointly:", c.targets.size());
        for (const calibration::JointTarget& t : c.targets)
          target += fmt::format(
              " '{}' {}{};", t.name, t.describe(),
              t.settings.empty() ? "" : fmt::format(" at {} = {}", t.settings[0].path, t.settings[0].value));
        target.pop_back();
      }
      fmt::print("[calibrate] is valid: target {}; free:{}; {} calibration(s), at most {} trials each\n",
                 target, free, c.for_each ? c.for_each->values.size() : 1, c.max_trials);
    } else {
      const sweep::SweepSpec sw = sweep::read_sweep_spec(study);
      fmt::print("[sweep] is valid: {} points ({} keys, {}), each a valid UCT\n", sw.points.size(), sw.axes.size(),
                 sw.grid ? "grid" : "zip");
    }
  }
}

}  // namespace

int check_command(const ScenarioInput& input, const SafetyOptions& safety) {
  const Scenario sc = load_input(input);
  print_warnings(sc);
  // Before any particle is made: a box of 1e9 particles is refused here at
  // once instead of being built for minutes.
  check_resources(sc, {.allow_large = safety.allow_large, .spacing_key = spacing_key(sc), .out_dir = {}});
  check_lab_tables(input);
  const std::string src = input.path ? input.path->string() : std::string("built-in default case");
  fmt::print("scenario {} is valid ({}-D, {} materials, {} bodies)\n\n", src, sc.dimension, sc.materials.size(),
             sc.bodies.size());
  for (const auto& [name, values] : sc.sections) print_values(fmt::format("[{}]", name), values, 0);
  fmt::print("  resolved: gravity = [{:g}] m/s^2, frame_interval = {:g} s\n\n",
             fmt::join(std::vector<double>(sc.gravity.begin(), sc.gravity.begin() + sc.dimension), ", "),
             sc.frame_interval);
  for (const auto& m : sc.materials)
    print_values(
        fmt::format("[materials.{}]{}", m.name,
                    m.calibrated_scheme.empty() ? ""
                                                : fmt::format(" (calibrated under the {} scheme, {})",
                                                              m.calibrated_scheme, m.from_file)),
        m.model_params, 0, true);

  for (const auto& b : sc.bodies)
    if (b.mesh) {
      fmt::print("\nbody {}:\n", b.name);
      for (const auto& line : b.mesh->report()) fmt::print("  {}\n", line);
    }

  const ParticleSetup setup = build_particles(sc);
  fmt::print("\nbodies:\n  {:<16} {:<12} {:<9} {:>10} {:>10} {:>10}\n", "name", "role", "shape", "fluid", "wall", "dummy");
  std::size_t total = 0;
  for (std::size_t i = 0; i < sc.bodies.size(); ++i) {
    const auto& c = setup.bodies[i];
    fmt::print("  {:<16} {:<12} {:<9} {:>10} {:>10} {:>10}\n", c.name, to_string(sc.bodies[i].role),
               to_string(sc.bodies[i].shape), c.fluid, c.wall, c.dummy);
    total += c.total();
  }
  fmt::print("  {:<16} {:<12} {:<9} {:>32}\n", "total", "", "", total);
  if (setup.removed_overlaps) {
    std::vector<std::string> by_wall;
    for (const auto& c : setup.bodies)
      if (c.removed_fluid) by_wall.push_back(fmt::format("{} inside {}", c.removed_fluid, c.name));
    fmt::print("  ({} fluid particles inside solid walls were removed: {})\n", setup.removed_overlaps,
               fmt::join(by_wall, ", "));
  }

  const double l0 = sc.spacing;
  if (!sc.inlets.empty()) {
    // What the lattice makes of each nozzle: particles per layer and the
    // mass flow they carry, against the nominal rho U A.
    const bool plane = sc.dimension == 2;
    const char* unit = plane ? "kg/(s m)" : "kg/s";
    fmt::print("\ninlets:\n");
    for (const auto& in : sc.inlets) {
      const std::size_t n = exit_offsets(in.direction, in.diameter, l0, sc.dimension).size();
      const double rho = sc.materials[in.material].density;
      const double area = plane ? in.diameter : std::numbers::pi * in.diameter * in.diameter / 4.0;
      const double flow = rho * in.speed * static_cast<double>(n) * std::pow(l0, sc.dimension - 1);
      fmt::print("  {:<16} {} per layer, {}a layer every {:.4g} s, mass flow {:.6g} {} (rho U A = {:.6g}), ",
                 in.name, n, in.speed_table.empty() ? "" : "at the table's largest speed ", l0 / in.speed,
                 flow, unit, rho * in.speed * area);
      fmt::print("buffer {:g} l0\n", in.buffer_length / l0);
    }
  }
  for (const auto& out : sc.outlets)
    fmt::print("{}outlet {}: [{:g}] .. [{:g}] m\n", &out == &sc.outlets.front() ? "\n" : "", out.name,
               fmt::join(out.min.begin(), out.min.begin() + sc.dimension, ", "),
               fmt::join(out.max.begin(), out.max.begin() + sc.dimension, ", "));
  const LatticeConstants nd = lattice_constants(sc.dimension, l0, sc.radius_number_density);
  const LatticeConstants lap = lattice_constants(sc.dimension, l0, sc.radius_laplacian);
  fmt::print("\nMPS constants (l0 = {:g} m):\n", l0);
  fmt::print("  number density / gradient: R = {:g} l0 = {:g} m, n0 = {:.6g}, {} neighbours\n",
             sc.radius_number_density / l0, sc.radius_number_density, nd.n0, nd.neighbours);
  fmt::print("  Laplacian:                 R = {:g} l0 = {:g} m, n0 = {:.6g}, lambda = {:.6g} l0^2 = {:.6g} m^2, {} neighbours\n",
             sc.radius_laplacian / l0, sc.radius_laplacian, lap.n0, lap.lambda / (l0 * l0), lap.lambda, lap.neighbours);

  ParticleCounts counts;
  for (const auto& c : setup.bodies) {
    counts.fluid += double(c.fluid);
    counts.wall += double(c.wall);
    counts.dummy += double(c.dummy);
  }
  // What the refusal of a run too large to fit goes by, before any particle
  // exists (app/resource_check), against what the bodies made.
  const ParticleCounts guessed = estimate_particle_counts(sc);
  const double emitted = inlet_particles(sc);
  fmt::print(
      "\nparticles estimated from the geometry (before building): {:.0f} fluid, {:.0f} wall, {:.0f} dummy; "
      "the bodies {:.0f} ({:+.1f} % of the {:.0f} built){}\n",
      guessed.fluid, guessed.wall, guessed.dummy, guessed.total() - emitted,
      100.0 * ((guessed.total() - emitted) / std::max(1.0, counts.total()) - 1.0), counts.total(),
      emitted > 0 ? fmt::format(", and up to {:.0f} from the inlets by the end time", emitted) : "");
  const MemoryEstimate mem = estimate_memory(sc, counts);
  // The model of the run's peak resident memory, term by term
  // (app/memory_estimate.hpp), and the size of one frame on disk.
  const double per = std::max(1.0, counts.total());
  const double mib = 1048576.0;
  fmt::print(
      "\nmemory estimate: {:.1f} MiB at the peak of the run ({:.0f} bytes per particle); one frame {:.1f} "
      "MiB "
      "on disk ({:.0f} bytes per particle)\n",
      mem.total_bytes() / mib, mem.total_bytes() / per, mem.frame_bytes / mib, mem.frame_bytes / per);
  const std::pair<const char*, double> terms[] = {
      {"process (binary, libraries, threads)", mem.baseline},
      {"particle arrays (state, spare, set-up)", mem.particles},
      {"per-particle step arrays", mem.particle_work},
      {"neighbour list", mem.neighbor_list},
      {"cell grid", mem.grid},
      {"gradient stencil", mem.stencil},
      {"coupled solve (pairs, rows)", mem.coupled_solve},
      {"pressure matrix", mem.pressure_matrix},
      {"viscosity matrix", mem.viscosity_matrix},
      {"preconditioners (AMG, Jacobi, ...)", mem.preconditioner},
      {"Krylov vectors", mem.krylov},
      {"freed heap kept by malloc", mem.heap_retained},
      {"transient (reallocation or frame)", mem.transient},
  };
  for (const auto& [name, bytes] : terms)
    if (bytes > 0) fmt::print("  {:<40} {:>9.1f} MiB {:>7.0f} B/particle\n", name, bytes / mib, bytes / per);
  return kExitSuccess;
}

}  // namespace mpsoil::app
