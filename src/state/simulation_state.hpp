#pragma once
// Everything a restart needs lives here, in one place: the particles, the
// clock, and the bookkeeping of rigid-body motion and output. Anything not
// in this struct must be derivable from it plus the scenario.
#include <cstdint>
#include <vector>

#include "core/vec.hpp"
#include "particles/particle_set.hpp"

namespace mpsoil {

struct SimulationState {
  explicit SimulationState(int dimension) : particles(dimension) {}

  ParticleSet particles;
  double time = 0.0;       // simulated time [s]
  std::uint64_t step = 0;  // completed time steps
  double dt = 0.0;         // the last step size [s]
  std::vector<Vec3> body_displacement;  // rigid-body offset from the initial position, per body [m]
  std::uint64_t frames_written = 0;
  double next_frame_time = 0.0;  // [s]
};

}  // namespace mpsoil
