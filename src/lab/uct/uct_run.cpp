#include "lab/uct/uct_run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "core/stopwatch.hpp"
#include "lab/uct/measured_curve.hpp"
#include "lab/uct/uct_test.hpp"
#include "output/atomic_file.hpp"
#include "output/csv_writer.hpp"
#include "output/html_report.hpp"
#include "output/svg_plot.hpp"
#include "simulation/simulation.hpp"
#include "state/byte_stream.hpp"
#include "state/checkpoint_store.hpp"

namespace mpsoil::uct {

const char* to_string(UctStatus s) {
  switch (s) {
    case UctStatus::Completed:
      return "completed";
    case UctStatus::StoppedAfterPeak:
      return "stopped-after-peak";
    case UctStatus::Collapsed:
      return "collapsed";
    case UctStatus::Failed:
      return "failed";
    case UctStatus::Interrupted:
      return "interrupted";
  }
  return "?";
}

namespace {

constexpr std::size_t kSpecimen = 0, kBottom = 1, kTop = 2;  // body order of the generated scenario

std::vector<CsvColumn> uct_columns() {
  return {{"time", "s"},
          {"strain", "-"},
          {"top_force_pressure", "N"},
          {"top_force_viscous", "N"},
          {"top_force", "N"},
          {"bottom_force_pressure", "N"},
          {"bottom_force_viscous", "N"},
          {"bottom_force", "N"},
          {"stress_nominal", "Pa"},
          {"stress", "Pa"},
          {"max_shear_rate", "1/s"},
          {"fluid_fraction", "-"},
          {"spread", "-"},
          {"dt", "s"},
          {"velocity_iterations", "-"},
          {"pressure_iterations", "-"}};
}

// The plot title's short form of yield_sentence.
std::string yielded_from(const std::vector<UctRow>& rows) {
  const YieldRecord y = yield_record(rows);
  return y.yielded() ? fmt::format("yielded from {:.2f} % strain", 100 * *y.strain_at_first_yield)
                     : std::string("did not yield");
}

void write_plot(const std::filesystem::path& file, const UctCase& c, const UctOutcome& o,
                const std::vector<std::pair<double, double>>& measured) {
  // From the first step on, as q_u is: the row at t = 0, before the plate
  // moves, holds under the classic scheme the spike of its first pressure
  // solve, which scaled the axis so that the curve was a flat line.
  PlotSeries sim{.label = "simulated (area-corrected)"};
  for (std::size_t k = 1; k < o.rows.size(); ++k) sim.points.emplace_back(o.rows[k].strain, o.rows[k].stress);
  std::vector<PlotSeries> series{sim};
  if (!measured.empty()) {
    PlotSeries m{.label = "measured", .points = measured, .color = "#2ca02c", .markers = true};
    series.push_back(std::move(m));
  }
  std::vector<PlotMarker> marks;
  if (o.strength)
    marks.push_back(
        {o.strength->strain_at_qu, o.strength->qu,
         fmt::format("q_u = {:.2f} kPa at {:.2f} %", o.strength->qu / 1e3, 100 * o.strength->strain_at_qu)});
  const PlotSpec spec{
      .title = fmt::format("UCT, l0 = {:g} mm ({}; {})", c.spec.spacing * 1e3, to_string(o.status),
                           yielded_from(o.rows)),
      .x_label = "axial strain [%]",
      .y_label = c.spec.dimension == 3 ? "axial stress [kPa]" : "axial stress [kPa] (plane strain)",
      .x_scale = 100.0,
      .y_scale = 1e-3};
  write_file_atomic(file, svg_line_plot(spec, series, marks));
}

// report.html: the summary, the curve and the parameters of the run.
void write_report(const std::filesystem::path& dir, const UctCase& c, const UctOutcome& o,
                  const nlohmann::json& summary) {
  std::string md = fmt::format("# UCT: {}\n\n", c.scenario.name);
  if (o.strength)
    md += fmt::format("**q_u = {:.2f} kPa** at strain {:.2f} %, E50 = {:.3g} MPa ({}); {}.\n\n",
                      o.strength->qu / 1e3, 100 * o.strength->strain_at_qu, o.strength->e50 / 1e6,
                      to_string(o.status), yield_sentence(o));
  md += "![area-corrected stress against strain](stress_strain.svg)\n\n## Summary (summary.json, SI)\n\n";
  md += markdown_table(flatten_json(summary));
  md +=
      "\n## Parameters (resolved, SI)\n\n" + markdown_table(flatten_json(c.scenario.resolved_json()), "key");
  write_html_report(dir, "UCT: " + c.scenario.name, md);
}

// The UCT's part of a checkpoint: every row so far (the curve, the CSV row
// count) and the wall time spent. A0 and the step count follow from the
// simulation state.
constexpr const char* kCheckpointSection = "uct";
static_assert(std::is_trivially_copyable_v<UctRow>);

std::string encode(const std::vector<UctRow>& rows, double wall_seconds) {
  ByteWriter w;
  w.vector(rows);
  w.value(wall_seconds);
  return w.take();
}

void restore(const std::string& bytes, std::vector<UctRow>& rows, double& wall_seconds) {
  try {
    ByteReader r(bytes);
    rows = r.vector<UctRow>();
    wall_seconds = r.value<double>();
    if (rows.empty() || !r.at_end()) throw ByteStreamError("unexpected length");
  } catch (const ByteStreamError& e) {
    throw RuntimeFailure(fmt::format("--resume: the UCT measurements in the checkpoint are damaged ({})", e.what()));
  }
}

}  // namespace

YieldRecord yield_record(const std::vector<UctRow>& rows) {
  YieldRecord y;
  for (const UctRow& r : rows) {
    y.max_fluid_fraction = std::max(y.max_fluid_fraction, r.fluid_fraction);
    if (!y.strain_at_first_yield && r.fluid_fraction > 0.0) y.strain_at_first_yield = r.strain;
  }
  return y;
}

std::string yield_sentence(const UctOutcome& o) {
  const YieldRecord y = yield_record(o.rows);
  if (y.yielded())
    return fmt::format("first yield at strain {:.2f} %, largest fluid fraction {:.1f} %",
                       100 * *y.strain_at_first_yield, 100 * y.max_fluid_fraction);
  if (o.strength && !o.strength->peak_found)
    return fmt::format("no failure: the specimen did not yield; q_u is the stress at {:.2f} % strain",
                       100 * o.strength->strain_at_qu);
  return "the specimen did not yield (no particle in the fluid state)";
}

namespace {

// summary.json: the status, the strength, whether and where the specimen
// yielded, and what the run was; returned for report.html.
nlohmann::json write_summary(const std::filesystem::path& dir, const UctCase& c, const UctOutcome& out) {
  const Scenario& sc = c.scenario;
  nlohmann::json j;
  j["status"] = to_string(out.status);
  if (!out.message.empty()) j["message"] = out.message;
  if (out.status == UctStatus::Collapsed || out.status == UctStatus::Failed ||
      out.status == UctStatus::StoppedAfterPeak) {
    j["event_time_s"] = out.event_time;
    j["event_strain"] = out.event_strain;
  }
  if (out.strength) {
    j[kStrengthResult] = out.strength->qu;
    j[kFailureStrainResult] = out.strength->strain_at_qu;
    j[kE50Result] = out.strength->e50;
    j["strain_50"] = out.strength->strain_50;
    j["peak_found"] = out.strength->peak_found;
  } else {
    j[kStrengthResult] = nullptr;
  }
  const YieldRecord y = yield_record(out.rows);
  j["yielded"] = y.yielded();
  j["max_fluid_fraction"] = y.max_fluid_fraction;
  j["strain_at_first_yield"] =
      y.yielded() ? nlohmann::json(*y.strain_at_first_yield) : nlohmann::json(nullptr);
  j["yield"] = yield_sentence(out);
  j["peak_strain"] = out.strength ? out.strength->strain_at_qu : 0.0;
  j["final_strain"] = out.rows.empty() ? 0.0 : out.rows.back().strain;
  j["steps"] = out.steps;
  j["wall_time_s"] = out.wall_seconds;
  j["area_m2"] = out.area;
  j["height_m"] = out.height;
  j["scheme"] = sc.scheme;
  j["particle_spacing_m"] = sc.spacing;
  j["dimension"] = sc.dimension;
  write_file_atomic(dir / "summary.json", j.dump(2) + "\n");
  return j;
}

// One row of uct.csv at the simulation's state: the plate forces, the
// stress, how much of the specimen has yielded and how far it spreads
// (`spread`: the farthest soil particle from the axis [m]).
UctRow measure_row(const Simulation& sim, const UctCase& c, double area, double height, double& spread) {
  const Scenario& sc = c.scenario;
  const int axis = sc.dimension - 1;
  const ParticleSet& ps = sim.state().particles;
  const auto forces = sim.body_forces();
  UctRow r;
  r.time = sim.state().time;
  r.strain = -sim.state().body_displacement[kTop][axis] / height;
  r.top_pressure = forces[kTop].pressure[axis];
  r.top_viscous = forces[kTop].viscous[axis];
  r.bottom_pressure = -forces[kBottom].pressure[axis];
  r.bottom_viscous = -forces[kBottom].viscous[axis];
  r.stress_nominal = (r.top_pressure + r.top_viscous) / area;
  r.stress = r.stress_nominal * (1.0 - r.strain);
  std::size_t fluid = 0, yielded = 0;
  spread = 0.0;
  const double rad = 0.5 * c.spec.diameter;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.role[i] != ParticleRole::Fluid) continue;
    ++fluid;
    if (sim.flow_state(i) == FlowState::Fluid) ++yielded;
    r.max_shear_rate = std::max(r.max_shear_rate, ps.shear_rate[i]);
    const double lateral = sc.dimension == 3 ? std::hypot(ps.x[i], ps.y[i]) : std::abs(ps.x[i]);
    spread = std::max(spread, lateral);
  }
  r.fluid_fraction = fluid ? double(yielded) / double(fluid) : 0.0;
  r.spread = spread / rad;
  r.dt = sim.last_report().dt;
  r.velocity_iterations = sim.last_report().viscosity.iterations;
  r.pressure_iterations = sim.last_report().pressure.iterations;
  return r;
}

}  // namespace

UctOutcome run_uct(const UctCase& c, const UctRunOptions& options) {
  const auto start = Clock::now();
  const Scenario& sc = c.scenario;
  UctOutcome out;
  out.height = c.spec.height;
  // Read before the run: a bad file is bad input, not a failure after it.
  const std::vector<std::pair<double, double>> measured =
      c.spec.measured.empty() ? std::vector<std::pair<double, double>>{}
                              : read_measured_curve(c.spec.measured, "[uct] measured", false);

  std::vector<CurvePoint> curve;
  double earlier_wall_seconds = 0.0;  // of the runs before a resume
  if (options.resume) {
    const auto it = options.resume->sections.find(kCheckpointSection);
    if (it == options.resume->sections.end())
      throw InputError("--resume: the checkpoint is not one of a UCT (it has no UCT measurements)");
    restore(it->second, out.rows, earlier_wall_seconds);
    out.steps = options.resume->state.step;
    for (std::size_t k = 1; k < out.rows.size(); ++k) curve.push_back({out.rows[k].strain, out.rows[k].stress});
  }
  std::optional<CsvWriter> csv;
  if (!options.out_dir.empty()) {
    if (options.resume)
      csv.emplace(CsvWriter::continue_after(options.out_dir / "uct.csv", uct_columns(), out.rows.size()));
    else
      csv.emplace(options.out_dir / "uct.csv", uct_columns());
  }

  SimulationOptions so{.out_dir = options.out_dir,
                       .quiet = options.quiet,
                       .checkpoints = options.checkpoints,
                       .resume_from = options.resume ? &options.resume->state : nullptr,
                       .progress_hook = options.progress_hook};
  so.checkpoint_sections = [&](CheckpointSections& sections) {
    if (csv) csv->sync();
    sections[kCheckpointSection] = encode(out.rows, earlier_wall_seconds + seconds_since(start));
  };
  const double soil_density = sc.materials[sc.bodies[kSpecimen].material].density;
  const double self_weight_stress = soil_density * c.spec.gravity * c.spec.height;
  // A viscous soil's stress under the plate is there from the first step
  // (eta times the rate); an elastic soil's rises from zero with E eps, so
  // for it "cannot carry its weight" means losing a load it once carried.
  const MaterialModel& soil_model = *sc.materials[sc.bodies[kSpecimen].material].instance;
  const bool stress_builds_up = soil_model.stress_memory() != nullptr;
  bool carried_weight = false;
  so.observer = [&](const Simulation& sim) {
    const ParticleSet& ps = sim.state().particles;
    if (out.area == 0.0) {
      // A0 from the particles: the specimen's volume N l0^d over H0, so the
      // stress is that of the discrete specimen (within 2 % of pi D^2/4 at
      // l0 = 3 mm, and converging with l0).
      out.area = double(ps.count(ParticleRole::Fluid)) * sim.constants().volume / out.height;
    }
    double spread = 0.0;
    const UctRow r = measure_row(sim, c, out.area, out.height, spread);
    const double rad = 0.5 * c.spec.diameter;
    out.rows.push_back(r);
    out.steps = sim.state().step;
    if (csv)
      csv->row({r.time, r.strain, r.top_pressure, r.top_viscous, r.top_pressure + r.top_viscous,
                r.bottom_pressure, r.bottom_viscous, r.bottom_pressure + r.bottom_viscous, r.stress_nominal,
                r.stress, r.max_shear_rate, r.fluid_fraction, r.spread, r.dt, double(r.velocity_iterations),
                double(r.pressure_iterations)});
    if (sim.state().step > 0) curve.push_back({r.strain, r.stress});
    // Collapse (paper Fig. 6: the sample flows like a fluid): it spreads far
    // beyond barrelling, or it cannot carry its own weight — the top plate
    // sees less than the self-weight stress rho g H0 once loading has begun.
    std::string collapse;
    carried_weight = carried_weight || r.stress >= self_weight_stress;
    if (spread > c.spec.collapse_spread * rad)
      collapse =
          fmt::format("soil spread to {:.1f} mm from the axis ({:.2f} radii)", spread * 1e3, spread / rad);
    else if (sim.state().step > 0 && c.spec.gravity > 0 && r.stress < self_weight_stress &&
             (carried_weight || !stress_builds_up))
      collapse = fmt::format(
          "it cannot carry its own weight: the axial stress {:.4g} kPa is below rho g H0 = {:.4g} kPa",
          r.stress / 1e3, self_weight_stress / 1e3);
    if (!collapse.empty()) {
      out.status = UctStatus::Collapsed;
      out.event_time = r.time;
      out.event_strain = r.strain;
      out.message = fmt::format("the specimen collapsed at t = {:.4g} s, strain {:.2f} %: {}", r.time,
                                100 * r.strain, collapse);
      return false;
    }
    if (c.spec.stop == StopRule::Jis && jis_may_stop(curve)) {
      out.status = UctStatus::StoppedAfterPeak;
      out.event_time = r.time;
      out.event_strain = r.strain;
      return false;
    }
    return true;
  };

  try {
    Simulation sim(sc, so);
    const RunStatus status = sim.run();
    out.last_checkpoint = sim.last_checkpoint();
    if (status == RunStatus::Interrupted) {
      out.status = UctStatus::Interrupted;
      out.interrupt_signal = sim.interrupt_signal();
      out.event_time = sim.state().time;
      out.event_strain = out.rows.empty() ? 0.0 : out.rows.back().strain;
    }
  } catch (const NumericalFault& e) {
    out.status = UctStatus::Failed;
    out.message = e.what();
    if (!out.rows.empty()) {
      out.event_time = out.rows.back().time;
      out.event_strain = out.rows.back().strain;
    }
  }
  out.strength = evaluate_strength(curve);
  out.wall_seconds = earlier_wall_seconds + seconds_since(start);

  // An interrupted run is not finished: its summary comes when it is.
  if (!options.out_dir.empty() && out.status != UctStatus::Interrupted) {
    const nlohmann::json summary = write_summary(options.out_dir, c, out);
    write_plot(options.out_dir / "stress_strain.svg", c, out, measured);
    write_report(options.out_dir, c, out, summary);
    // The results are complete: nothing is left to resume.
    CheckpointStore(options.out_dir / "checkpoints", 1).remove_all();
  }
  return out;
}

}  // namespace mpsoil::uct
