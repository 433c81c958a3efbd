#pragma once
// What one time step did: step size, the linear solves and where the time
// went. Goes into the CSV log and the progress line.
#include <string>

namespace mpsoil {

struct SolveStats {
  int iterations = 0;
  double relative_residual = 0.0;
  bool converged = true;
};

struct StepReport {
  double dt = 0.0;
  bool implicit_viscosity = false;
  SolveStats viscosity;  // the worst component
  SolveStats pressure;
  std::size_t surface_particles = 0;
  std::size_t collisions = 0;
  double max_speed = 0.0;  // fluid, after the step [m/s]
  double density_dt = 0.0;  // the step of the density term's stiffness (pressure.density_step_factor) [s]
  // Wall-clock seconds per phase.
  double t_neighbors = 0.0, t_viscosity = 0.0, t_pressure_assembly = 0.0, t_pressure_solve = 0.0, t_other = 0.0;
  double t_surface_tension = 0.0;
};

}  // namespace mpsoil
