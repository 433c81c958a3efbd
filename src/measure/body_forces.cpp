#include "measure/body_forces.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "mps/pair_loop.hpp"
#include "solver/viscosity_step.hpp"

namespace mpsoil {

std::vector<BodyForce> measure_body_forces(const ParticleSet& ps, const NeighborList& nl,
                                           const ParticleProperties& props, const MpsConstants& c,
                                           const std::vector<Vec3>& patches, std::size_t body_count,
                                           std::span<const WallSurfacePoint> no_slip_surface) {
  const std::size_t n = ps.size();
  // Per-thread accumulators, summed in thread order: deterministic for a
  // fixed thread count.
  std::vector<std::vector<BodyForce>> partial;
#pragma omp parallel
  {
#pragma omp single
    partial.assign(static_cast<std::size_t>(omp_get_num_threads()), std::vector<BodyForce>(body_count));
    auto& mine = partial[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(static)
    for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(n); ++k) {
      const auto i = static_cast<std::size_t>(k);
      if (ps.role[i] == ParticleRole::Wall) {
        const Vec3& an = patches[ps.id[i]];
        BodyForce& f = mine[ps.body[i]];
        f.pressure = f.pressure - ps.pressure[i] * an;
        continue;
      }
      if (ps.role[i] != ParticleRole::Fluid) continue;
      const double eta_i = props.viscosity[i];
      for_each_pair<true>(ps, nl, i, c.r_lap, [&](std::uint32_t j, double dx, double dy, double dz, double, double w) {
        if (ps.role[j] == ParticleRole::Fluid || !props.no_slip[j]) return;
        BodyForce& f = mine[ps.body[j]];
        const double mirror =
            no_slip_surface.empty() ? 1.0 : mirror_factor(no_slip_surface[ps.id[j]], dx, dy, dz, 0.5 * c.spacing);
        const double a = c.volume * c.lap_coef * pair_viscosity(eta_i, 0.0, false) * w * mirror;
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
