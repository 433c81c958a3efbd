#pragma once
// Everything a restart needs lives here, in one place: the particles, the
// clock, and the bookkeeping of rigid-body motion and output. Anything not
// in this struct must be derivable from it plus the scenario.
#include <cstdint>
#include <vector>

#include "core/vec.hpp"
#include "particles/particle_set.hpp"

namespace mpsoil {

// What an inlet has emitted so far (simulation/inflow.hpp).
struct InletState {
  // Length of fluid that has left the exit, the integral of the speed over
  // time [m]; the layers follow from it, so their count never drifts.
  double emitted_length = 0.0;
  std::uint64_t layers = 0;     // layers emitted
  std::uint64_t particles = 0;  // particles emitted
  double mass = 0.0;            // mass emitted [kg; kg/m in 2-D]
};

// What an outlet has removed so far.
struct OutletState {
  std::uint64_t particles = 0;
  double mass = 0.0;  // [kg; kg/m in 2-D]
};

struct SimulationState {
  explicit SimulationState(int dimension) : particles(dimension) {}

  ParticleSet particles;
  double time = 0.0;                    // simulated time [s]
  std::uint64_t step = 0;               // completed time steps
  double dt = 0.0;                      // the last step size [s]
  std::vector<Vec3> body_displacement;  // rigid-body offset from the initial position, per body [m]
  // The largest fluid acceleration of the last step [m/s^2]: the classic
  // scheme's next step size depends on it.
  double last_max_accel = 0.0;
  // The largest acceleration the pressure gave a fluid particle in the
  // last step [m/s^2]: it caps the step of the density term's stiffness
  // (pressure.density_step_factor).
  double last_pressure_accel = 0.0;
  // Output bookkeeping: frames listed in the PVD and rows in log.csv, so a
  // restart continues both without a duplicated or missing entry.
  std::uint64_t frames_written = 0;
  double next_frame_time = 0.0;  // [s]
  std::uint64_t log_rows = 0;
  // Inflow and outflow: the id the next new particle gets (ids are never
  // reused), and the tallies of each inlet and outlet, in scenario order.
  std::uint32_t next_id = 0;
  std::vector<InletState> inlets;
  std::vector<OutletState> outlets;
};

}  // namespace mpsoil
