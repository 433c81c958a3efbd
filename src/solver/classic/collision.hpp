#pragma once
// Collision term against particle clumping (Lee et al. 2011): two particles
// closer than the collision distance that approach each other exchange
// momentum along their line of centres, with a coefficient of restitution.
// Walls act as infinitely heavy partners.
#include <cstdint>
#include <vector>

#include "neighbors/neighbor_list.hpp"
#include "solver/classic/classic_settings.hpp"
#include "solver/mps_constants.hpp"
#include "solver/particle_properties.hpp"

namespace mpsoil {

class CollisionStep {
 public:
  // Returns the number of colliding pairs seen from fluid particles. Every
  // particle's velocity change is computed from the velocities before the
  // step (Jacobi style), so the result does not depend on the order or the
  // thread count.
  std::size_t apply(ParticleSet& ps, const NeighborList& nl, const ParticleProperties& props,
                    const MpsConstants& c, const CollisionSettings& settings, double dt);

 private:
  std::vector<double> dux_, duy_, duz_;
  std::vector<std::uint32_t> count_;  // pairs hit per particle
};

}  // namespace mpsoil
