#pragma once
// Force that the fluid exerts on each rigid body, split into the pressure
// and the viscous part. The pressure part integrates the wall particles'
// pressure over the body's wetted surface (see wall_patches.hpp); the
// viscous part is the reaction to the viscous Laplacian pairs (paper Eq. 6)
// between the body's particles and the fluid, which are antisymmetric and so
// a true force balance. In 2-D the forces are per unit depth [N/m].
#include <vector>

#include "core/vec.hpp"
#include "neighbors/neighbor_list.hpp"
#include "solver/mps_constants.hpp"
#include "solver/particle_properties.hpp"

namespace mpsoil {

struct BodyForce {
  Vec3 pressure{0, 0, 0};
  Vec3 viscous{0, 0, 0};
  Vec3 total() const { return pressure + viscous; }
};

std::vector<BodyForce> measure_body_forces(const ParticleSet& ps, const NeighborList& nl,
                                           const ParticleProperties& props, const MpsConstants& c,
                                           const std::vector<Vec3>& patches, std::size_t body_count);

}  // namespace mpsoil
