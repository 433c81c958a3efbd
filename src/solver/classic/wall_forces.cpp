#include "solver/classic/wall_forces.hpp"

#include <algorithm>
#include <cmath>

#include "mps/pair_loop.hpp"
#include "solver/classic/viscosity_step.hpp"

namespace mpsoil {

std::vector<BodyForce> measure_body_forces(const ParticleSet& ps, const NeighborList& nl,
                                           const ParticleProperties& props, const MpsConstants& c,
                                           const std::vector<Vec3>& patches, std::size_t body_count,
                                           std::span<const WallSurfacePoint> no_slip_surface) {
  const std::size_t n = ps.size();
  // Accumulators per fixed chunk of particles, summed in chunk order: the
  // chunks depend only on n, so the forces are bitwise the same for any
  // thread count (per-thread accumulators made them differ in the last bits
  // between 1 and 2 threads).
  const std::size_t chunks = std::clamp<std::size_t>(n / 1024, 1, 64);
  std::vector<std::vector<BodyForce>> partial(chunks, std::vector<BodyForce>(body_count));
#pragma omp parallel for schedule(static) if (n > 4096)
  for (std::ptrdiff_t ck = 0; ck < static_cast<std::ptrdiff_t>(chunks); ++ck) {
    auto& mine = partial[static_cast<std::size_t>(ck)];
    const std::size_t b = n * static_cast<std::size_t>(ck) / chunks;
    const std::size_t e = n * static_cast<std::size_t>(ck + 1) / chunks;
    // Walked from the body's side: its rows are a fraction of the fluid's
    // (a quarter in the 2-D dam break), and the pairs are the same.
    for (std::size_t j = b; j < e; ++j) {
      if (ps.role[j] == ParticleRole::Fluid) continue;
      BodyForce& f = mine[ps.body[j]];
      if (ps.role[j] == ParticleRole::Wall) f.pressure = f.pressure - ps.pressure[j] * patches[ps.id[j]];
      if (!props.no_slip[j]) continue;
      // Most rows of a wall's inner layers hold no fluid particle: a look at
      // the roles skips them before the pair loop's geometry (3-D dam break:
      // the measurement was 3.7 % of a one-core run).
      const auto row = nl.neighbors_within(j, c.r_lap);
      const auto is_fluid = [&](std::uint32_t i) { return ps.role[i] == ParticleRole::Fluid; };
      if (std::none_of(row.begin(), row.end(), is_fluid)) continue;
      const WallSurfacePoint* surface = no_slip_surface.empty() ? nullptr : &no_slip_surface[ps.id[j]];
      for_each_pair<true>(
          ps, nl, j, c.r_lap, [&](std::uint32_t i, double dx, double dy, double dz, double, double w) {
            if (ps.role[i] != ParticleRole::Fluid) return;
            // x_j - x_i, as the viscosity step sees the pair from the fluid.
            const double mirror = surface ? mirror_factor(*surface, -dx, -dy, -dz, 0.5 * c.spacing) : 1.0;
            const double a =
                c.volume * c.lap_coef * pair_viscosity(props.viscosity[i], 0.0, false) * w * mirror;
            f.viscous[0] += a * (ps.vx[i] - ps.vx[j]);
            f.viscous[1] += a * (ps.vy[i] - ps.vy[j]);
            f.viscous[2] += a * (ps.vz[i] - ps.vz[j]);
          });
    }
  }
  std::vector<BodyForce> total(body_count);
  for (const auto& p : partial)
    for (std::size_t b = 0; b < body_count; ++b) {
      total[b].pressure = total[b].pressure + p[b].pressure;
      total[b].viscous = total[b].viscous + p[b].viscous;
    }
  return total;
}

}  // namespace mpsoil
