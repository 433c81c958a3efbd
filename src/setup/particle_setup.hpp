#pragma once
// Scenario -> particles: turns every body of a scenario into lattice
// particles (fluid) or wall and dummy layers (rigid bodies).
#include <memory>
#include <string>
#include <vector>

#include "geometry/body_shape.hpp"
#include "particles/particle_set.hpp"
#include "scenario/scenario.hpp"

namespace mpsoil {

struct BodyParticleCounts {
  std::string name;
  std::size_t fluid = 0, wall = 0, dummy = 0;
  std::size_t removed_fluid = 0;  // solid walls: fluid particles inside this wall, removed
  std::size_t total() const { return fluid + wall + dummy; }
};

struct ParticleSetup {
  ParticleSet particles;
  std::vector<BodyParticleCounts> bodies;  // in scenario order
  std::size_t removed_overlaps = 0;        // fluid particles dropped inside solid walls
};

// Walls are built first; fluid particles that fall inside a solid wall are
// then removed and counted, so a fluid body may overlap a plate.
ParticleSetup build_particles(const Scenario& scenario);

}  // namespace mpsoil
