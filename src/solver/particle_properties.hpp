#pragma once
// Per-particle material properties for one step: density and apparent
// viscosity, and what kind of boundary a wall particle is. Recomputed each
// step from the materials (cheap), so nothing here needs to survive a
// restart or follow the particle sort.
#include <cstdint>
#include <span>
#include <vector>

#include "particles/particle_set.hpp"
#include "scenario/scenario.hpp"

namespace mpsoil {

struct ParticleProperties {
  std::vector<double> density;    // [kg/m^3]; walls: the density of the fluid they hold
  std::vector<double> viscosity;  // [Pa*s]; walls: unused
  std::vector<std::uint8_t> no_slip;  // walls: 1 if the wall holds the fluid by viscous stress
  double max_viscosity = 0.0;     // over fluid particles
  double min_density = 0.0;       // over fluid particles
};

// `shear_rate` may be empty (Newtonian materials do not need it).
void update_properties(const Scenario& sc, const ParticleSet& ps, std::span<const double> shear_rate,
                       ParticleProperties& props);

}  // namespace mpsoil
