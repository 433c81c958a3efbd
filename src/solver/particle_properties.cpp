#include "solver/particle_properties.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mps/pair_loop.hpp"

namespace mpsoil {

void update_properties(std::span<const MaterialSpec> materials, std::span<const BodySpec> bodies,
                       const ParticleSet& ps, std::span<const double> shear_rate, ParticleProperties& props) {
  const std::size_t n = ps.size();
  props.density.resize(n);
  props.viscosity.resize(n);
  props.no_slip.resize(n);
  // A wall's pressure row must use the density of the fluid it holds, not
  // its own (steel would make the wall pressure 8x too large): walls take
  // the largest fluid density of the scenario.
  double wall_density = 0.0, lightest = std::numeric_limits<double>::infinity();
  for (const auto& b : bodies)
    if (b.role == BodyRole::Fluid) {
      wall_density = std::max(wall_density, materials[b.material].density);
      lightest = std::min(lightest, materials[b.material].density);
    }
  if (wall_density == 0.0) wall_density = materials.empty() ? 1000.0 : materials[0].density;
  props.reference_density = wall_density;
  props.uniform_density = !(lightest < wall_density);

  double eta_max = 0.0, eta_min = std::numeric_limits<double>::infinity(),
         rho_min = std::numeric_limits<double>::infinity();
  const auto sn = static_cast<std::ptrdiff_t>(n);
  // clang-format off
#pragma omp parallel for schedule(static) reduction(max : eta_max) reduction(min : eta_min, rho_min) if (sn > 8192)
  // clang-format on
  for (std::ptrdiff_t k = 0; k < sn; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const MaterialSpec& m = materials[ps.material[i]];
    if (ps.role[i] == ParticleRole::Fluid) {
      props.density[i] = m.density;
      props.viscosity[i] = m.instance->viscosity(shear_rate.empty() ? 0.0 : shear_rate[i]);
      props.no_slip[i] = 0;
      eta_max = std::max(eta_max, props.viscosity[i]);
      eta_min = std::min(eta_min, props.viscosity[i]);
      rho_min = std::min(rho_min, m.density);
    } else {
      props.density[i] = wall_density;
      props.viscosity[i] = 0.0;
      props.no_slip[i] = bodies[ps.body[i]].free_slip ? 0 : 1;
    }
  }
  props.max_viscosity = eta_max;
  props.min_viscosity = std::isfinite(eta_min) ? eta_min : 0.0;
  props.min_density = std::isfinite(rho_min) ? rho_min : wall_density;
}

void set_wall_densities(const ParticleSet& ps, const NeighborList& nl, double radius, ParticleProperties& props) {
  if (props.uniform_density) return;
  const std::size_t n = ps.size();
  for_each_row(n, nl, [&](std::size_t i, auto periodic) {
    if (ps.role[i] == ParticleRole::Fluid) return;
    double sum_w = 0.0, sum_rho = 0.0;
    for_each_pair<decltype(periodic)::value>(ps, nl, i, radius, [&](std::uint32_t j, double, double, double, double, double w) {
      if (ps.role[j] != ParticleRole::Fluid) return;
      sum_w += w;
      sum_rho += w * props.density[j];
    });
    props.density[i] = sum_w > 0.0 ? sum_rho / sum_w : props.reference_density;
  });
}

}  // namespace mpsoil
