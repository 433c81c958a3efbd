#pragma once
// Force that the fluid exerts on each rigid body, split into the pressure
// and the viscous part. Each part is the reaction to what the body's
// particles contribute to the fluid's momentum equation: the pressure
// gradient pairs (paper Eq. 5, against p_hat) and the viscous Laplacian
// pairs (Eq. 6). In 2-D the forces are per unit depth [N/m].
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
                                           std::size_t body_count);

}  // namespace mpsoil
