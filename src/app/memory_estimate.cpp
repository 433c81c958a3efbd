#include "app/memory_estimate.hpp"

#include <algorithm>
#include <cstdint>

#include "mps/lattice.hpp"

namespace mpsoil::app {

MemoryEstimate estimate_memory(const Scenario& sc, const ParticleCounts& counts) {
  const double n = counts.total();
  const double r_max = std::max(sc.radius_number_density, sc.radius_laplacian);
  const LatticeConstants lc = lattice_constants(sc.dimension, sc.spacing, r_max);
  MemoryEstimate m;
  const double per_particle_fields = 8 * sizeof(double) + sizeof(std::uint32_t) + 2 * sizeof(std::uint16_t) + 1;
  m.particles = per_particle_fields * n;
  m.neighbor_list = (double(lc.neighbours) * sizeof(std::uint32_t) + sizeof(std::uint64_t)) * n;
  m.grid = 3.0 * sizeof(std::uint32_t) * n;  // sort order, cell of particle, cell starts (about one per particle)
  // Positions, velocity and pressure as Float64, role as UInt8, the cells.
  m.frame_bytes = n * (3 * 8 + 3 * 8 + 8 + 1 + 8 + 8 + 1);
  return m;
}

}  // namespace mpsoil::app
