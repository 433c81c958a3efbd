#include "solver/classic/collision.hpp"

#include "core/parallel.hpp"
#include "mps/pair_loop.hpp"

namespace mpsoil {

std::size_t CollisionStep::apply(ParticleSet& ps, const NeighborList& nl, const ParticleProperties& props,
                                 const MpsConstants& c, const CollisionSettings& s, double dt) {
  const std::size_t n = ps.size();
  // Only fluid rows are written, and only they are read below.
  dux_.resize(n);
  duy_.resize(n);
  duz_.resize(n);
  count_.resize(n);
  const double e = s.restitution;
  std::vector<std::uint32_t>& count = count_;
  for_each_row(n, nl, [&](std::size_t i, auto periodic) {
    if (ps.role[i] != ParticleRole::Fluid) return;
    double ax = 0, ay = 0, az = 0;
    std::size_t hits = 0;
    for_each_neighbor<decltype(periodic)::value>(
        ps, nl, i, s.distance, [&](std::uint32_t j, double dx, double dy, double dz, double r2) {
          // Normal approach speed: positive when the pair closes in.
          const double vn =
              ((ps.vx[i] - ps.vx[j]) * dx + (ps.vy[i] - ps.vy[j]) * dy + (ps.vz[i] - ps.vz[j]) * dz) /
              std::sqrt(r2);
          if (vn <= 0.0) return;
          const bool fluid = ps.role[j] == ParticleRole::Fluid;
          // Share of the exchange that i takes: m_j / (m_i + m_j); all of it
          // against a wall.
          const double share = fluid ? props.density[j] / (props.density[i] + props.density[j]) : 1.0;
          const double impulse = (1.0 + e) * share * vn / std::sqrt(r2);
          ax -= impulse * dx;
          ay -= impulse * dy;
          az -= impulse * dz;
          ++hits;
        });
    dux_[i] = ax;
    duy_[i] = ay;
    duz_[i] = az;
    count[i] = static_cast<std::uint32_t>(hits);
  });
  const bool three_d = c.dimension == 3;
  std::size_t pairs = 0;
  const auto m = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(static) reduction(+ : pairs) if (n > kParallelMinItems)
  for (std::int64_t k = 0; k < m; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (ps.role[i] != ParticleRole::Fluid || count[i] == 0) continue;
    pairs += count[i];
    ps.vx[i] += dux_[i];
    ps.vy[i] += duy_[i];
    ps.x[i] += dt * dux_[i];
    ps.y[i] += dt * duy_[i];
    if (three_d) {
      ps.vz[i] += duz_[i];
      ps.z[i] += dt * duz_[i];
    }
  }
  return pairs;
}

}  // namespace mpsoil
