#include "solver/consistent/wall_guard.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/parallel.hpp"

namespace mpsoil {

namespace {

// The outward normal of body b's surface at x (the gradient of the signed
// distance, by central differences over a hundredth of a spacing).
Vec3 surface_normal(const WallDistance& walls, std::size_t b, const Vec3& x, const Vec3& offset, double h,
                    int dimension) {
  Vec3 n{0.0, 0.0, 0.0};
  for (int a = 0; a < dimension; ++a) {
    Vec3 lo = x, hi = x;
    lo[a] -= h;
    hi[a] += h;
    n[a] = (walls(b, hi, offset) - walls(b, lo, offset)) / (2.0 * h);
  }
  const double len = norm(n);
  return len > 0.0 ? (1.0 / len) * n : n;
}

}  // namespace

std::size_t guard_walls(ParticleSet& ps, const NeighborList& nl, const WallDistance& walls,
                        std::span<const Vec3> offsets, double spacing, int dimension) {
  const double guard = 0.25 * spacing;
  const double h = 0.01 * spacing;
  std::vector<std::uint8_t> moved(ps.size(), 0);
  parallel_for(ps.size(), [&](std::size_t i) {
    if (ps.role[i] != ParticleRole::Fluid) return;
    // Each wall the particle had a particle of as neighbour, once.
    std::uint32_t last_body = UINT32_MAX;  // neighbours come sorted by cell, so mostly by body
    for (const std::uint32_t j : nl.neighbors(i)) {
      if (ps.role[j] == ParticleRole::Fluid || ps.body[j] == last_body) continue;
      const std::uint32_t b = ps.body[j];
      last_body = b;
      const Vec3 x = ps.position(i);
      const double d = walls(b, x, offsets[b]);
      if (d >= guard) continue;
      const Vec3 n = surface_normal(walls, b, x, offsets[b], h, dimension);
      if (norm(n) == 0.0) continue;
      const Vec3 to = x + (guard - d) * n;
      ps.x[i] = to[0];
      ps.y[i] = to[1];
      if (dimension == 3) ps.z[i] = to[2];
      // The wall's velocity normal to it is prescribed (also on a free-slip
      // plate), and its particle j carries it.
      const Vec3 relative = ps.velocity(i) - ps.velocity(j);
      const double into = dot(relative, n);
      if (into < 0.0) {
        ps.vx[i] -= into * n[0];
        ps.vy[i] -= into * n[1];
        if (dimension == 3) ps.vz[i] -= into * n[2];
      }
      moved[i] = 1;
    }
  });
  return static_cast<std::size_t>(std::count(moved.begin(), moved.end(), std::uint8_t{1}));
}

}  // namespace mpsoil
