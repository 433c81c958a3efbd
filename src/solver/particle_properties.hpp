#pragma once
// Per-particle material properties for one step: density and apparent
// viscosity, and what kind of boundary a wall particle is. Recomputed each
// step from the materials (cheap), so nothing here needs to survive a
// restart or follow the particle sort.
#include <cstdint>
#include <span>
#include <vector>

#include "geometry/body_spec.hpp"
#include "models/material_spec.hpp"
#include "neighbors/neighbor_list.hpp"
#include "particles/particle_set.hpp"

namespace mpsoil {

struct ParticleProperties {
  std::vector<double> density;    // [kg/m^3]; walls: the density of the fluid they hold
  std::vector<double> viscosity;  // [Pa*s]; walls: unused
  std::vector<std::uint8_t> no_slip;  // walls: 1 if the wall holds the fluid by viscous stress
  double max_viscosity = 0.0;     // over fluid particles
  double min_viscosity = 0.0;     // over fluid particles
  double min_density = 0.0;       // over fluid particles
  // The largest fluid density of the scenario: the scale of the pressure
  // equation, and the density of every wall while all fluids share one.
  double reference_density = 0.0;
  // Whether every fluid material has the same density. Then the pair
  // density (rho_i + rho_j)/2 of the pressure terms is rho everywhere and
  // the solver skips it, so single-material runs do not pay for it.
  bool uniform_density = true;
};

// `shear_rate` may be empty (Newtonian materials do not need it).
void update_properties(std::span<const MaterialSpec> materials, std::span<const BodySpec> bodies,
                       const ParticleSet& ps, std::span<const double> shear_rate, ParticleProperties& props);

// With fluids of different densities a wall particle takes the mean
// density of the fluid particles within `radius` (weighted by w), so a
// tank holding water over soil has "water" walls above the interface and
// "soil" walls below it; walls with no fluid near keep the reference
// density. Does nothing while the density is uniform.
void set_wall_densities(const ParticleSet& ps, const NeighborList& nl, double radius, ParticleProperties& props);

// rho_i / rho_ij with the pair density rho_ij = (rho_i + rho_j)/2 of the
// multi-density pressure terms (Shakibaeinia & Jin 2012; Khayyer & Gotoh
// 2013): exactly 1 for equal densities.
inline double pair_density_ratio(double rho_i, double rho_j) { return 2.0 * rho_i / (rho_i + rho_j); }

}  // namespace mpsoil
