#include "simulation/run_log.hpp"

#include <fmt/format.h>

#include <string>

namespace mpsoil {

RunLog::RunLog(const Scenario& sc, const std::filesystem::path& dir, bool resumed,
               const SimulationState& state, bool surface_tension)
    : sc_(sc), surface_tension_(surface_tension) {
  std::vector<CsvColumn> cols = {{"time", "s"},
                                 {"step", "-"},
                                 {"dt", "s"},
                                 {"pressure_iterations", "-"},
                                 {"pressure_residual", "-"},
                                 {"viscosity_iterations", "-"},
                                 {"viscosity_residual", "-"},
                                 {"implicit_viscosity", "-"},
                                 {"surface_particles", "-"},
                                 {"collisions", "-"},
                                 {"max_speed", "m/s"},
                                 {"density_dt", "s"}};
  const std::string force_unit = sc.dimension == 2 ? "N/m" : "N";
  for (const auto& b : sc.bodies) {
    if (b.role == BodyRole::Fluid) continue;
    for (const char* part : {"pressure", "viscous"})
      for (int a = 0; a < sc.dimension; ++a)
        cols.push_back({fmt::format("{}_force_{}_{}", b.name, "xyz"[a], part), force_unit});
  }
  // Inflow and outflow: cumulative particle counts, and the mass that
  // crossed in the step over the step size (a layer at a time, so spiky).
  const std::string mass_flow_unit = sc.dimension == 2 ? "kg/(s*m)" : "kg/s";
  cols.push_back({"fluid_particles", "-"});
  for (const auto& in : sc.inlets) {
    cols.push_back({fmt::format("{}_emitted", in.name), "-"});
    cols.push_back({fmt::format("{}_mass_flow", in.name), mass_flow_unit});
  }
  for (const auto& out : sc.outlets) {
    cols.push_back({fmt::format("{}_removed", out.name), "-"});
    cols.push_back({fmt::format("{}_mass_flow", out.name), mass_flow_unit});
  }
  for (const char* t : {"t_neighbors", "t_viscosity", "t_pressure_assembly", "t_pressure_solve", "t_other"})
    cols.push_back({t, "s"});
  if (surface_tension_) cols.push_back({"t_surface_tension", "s"});
  cols.push_back({"wall_time", "s"});
  if (resumed)
    csv_.emplace(CsvWriter::continue_after(dir / "log.csv", std::move(cols), state.log_rows));
  else
    csv_.emplace(dir / "log.csv", std::move(cols));
}

void RunLog::row(const SimulationState& state, const StepReport& r, const FlowReport& flow,
                 const std::vector<BodyForce>& forces, double wall_seconds) {
  std::vector<double> row = {state.time,
                             double(state.step),
                             r.dt,
                             double(r.pressure.iterations),
                             r.pressure.relative_residual,
                             double(r.viscosity.iterations),
                             r.viscosity.relative_residual,
                             r.implicit_viscosity ? 1.0 : 0.0,
                             double(r.surface_particles),
                             double(r.collisions),
                             r.max_speed,
                             r.density_dt};
  for (std::size_t b = 0; b < sc_.bodies.size(); ++b) {
    if (sc_.bodies[b].role == BodyRole::Fluid) continue;
    for (const Vec3* v : {&forces[b].pressure, &forces[b].viscous})
      for (int a = 0; a < sc_.dimension; ++a) row.push_back((*v)[a]);
  }
  row.push_back(double(state.particles.count(ParticleRole::Fluid)));
  // The row at t = 0 comes before any step: nothing has crossed yet.
  const double per_dt = state.step > 0 && r.dt > 0 ? 1.0 / r.dt : 0.0;
  for (std::size_t k = 0; k < sc_.inlets.size(); ++k) {
    row.push_back(double(state.inlets[k].particles));
    row.push_back(state.step > 0 ? flow.emitted_mass[k] * per_dt : 0.0);
  }
  for (std::size_t o = 0; o < sc_.outlets.size(); ++o) {
    row.push_back(double(state.outlets[o].particles));
    row.push_back(state.step > 0 ? flow.removed_mass[o] * per_dt : 0.0);
  }
  for (double t : {r.t_neighbors, r.t_viscosity, r.t_pressure_assembly, r.t_pressure_solve, r.t_other})
    row.push_back(t);
  if (surface_tension_) row.push_back(r.t_surface_tension);
  row.push_back(wall_seconds);
  csv_->row(row);
}

}  // namespace mpsoil
