#include "solver/free_surface.hpp"

#include <algorithm>
#include <cmath>

#include "mps/pair_loop.hpp"
#include "solver/pressure_step.hpp"

namespace mpsoil {

std::size_t detect_free_surface(const ParticleSet& ps, const NeighborList& nl, const MpsConstants& c,
                                const PressureSettings& settings, std::vector<std::uint8_t>& surface) {
  const std::size_t n = ps.size();
  surface.assign(n, 0);
  const double n_limit = settings.surface_threshold * c.n0_nd;
  const double sparse_limit = settings.sparse_threshold * c.n0_nd;
  const double count_limit = settings.neighbor_threshold * c.neighbours_nd;
  const double asym_limit = settings.asymmetry_threshold * c.n0_nd * c.spacing;
  const SurfaceDetection mode = settings.surface_detection;
  for_each_row(n, nl, [&](std::size_t i, auto periodic) {
    if (!has_pressure(ps.role[i])) return;
    const double ni = ps.number_density[i];
    bool s = ni < n_limit;
    constexpr bool P = decltype(periodic)::value;
    if (mode == SurfaceDetection::NeighborCount && !s) {
      // The neighbour count sees a missing half-space that a compressed
      // number density can hide.
      int count = 0;
      for_each_neighbor<P>(ps, nl, i, c.r_nd, [&](std::uint32_t, auto...) { ++count; });
      s = count < count_limit;
    } else if (mode == SurfaceDetection::Asymmetry && s && ni >= sparse_limit) {
      double ax = 0, ay = 0, az = 0;
      for_each_pair<P>(ps, nl, i, c.r_nd, [&](std::uint32_t, double dx, double dy, double dz, double, double w) {
        ax += w * dx;
        ay += w * dy;
        az += w * dz;
      });
      s = ax * ax + ay * ay + az * az > asym_limit * asym_limit;
    }
    surface[i] = s ? 1 : 0;
  });
  return static_cast<std::size_t>(std::count(surface.begin(), surface.end(), std::uint8_t{1}));
}

}  // namespace mpsoil
