#pragma once
// The memory a run will need, estimated before any particle is made: the
// model that `mpsoil check` prints and that a run is refused by when it would
// not fit (app/resource_check).
#include <cstddef>

#include "scenario/scenario.hpp"

namespace mpsoil::app {

// Particles of a run by role; estimated from the geometry before the bodies
// are built, or counted after.
struct ParticleCounts {
  double fluid = 0, wall = 0, dummy = 0;
  double total() const { return fluid + wall + dummy; }
};

struct MemoryEstimate {
  double particles = 0, neighbor_list = 0, grid = 0;  // bytes
  double frame_bytes = 0;                             // one frame (VTU) on disk
  double total_bytes() const { return particles + neighbor_list + grid; }
};

// What a run of these particles will hold at its peak, from the lattice
// neighbour count at the largest radius.
MemoryEstimate estimate_memory(const Scenario& sc, const ParticleCounts& counts);

}  // namespace mpsoil::app
