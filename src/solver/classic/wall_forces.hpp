#pragma once
// Force that the fluid exerts on each rigid body, split into the pressure
// and the viscous part. The pressure part integrates the wall particles'
// pressure over the body's wetted surface (see wall_patches.hpp); the
// viscous part is the reaction to the viscous Laplacian pairs (paper Eq. 6)
// between the body's particles and the fluid, which are antisymmetric and so
// a true force balance. In 2-D the forces are per unit depth [N/m].
#include <span>
#include <vector>

#include "core/vec.hpp"
#include "neighbors/neighbor_list.hpp"
#include "solver/body_force.hpp"
#include "solver/classic/wall_surface.hpp"
#include "solver/mps_constants.hpp"
#include "solver/particle_properties.hpp"

namespace mpsoil {

// `no_slip_surface`: the surface the viscosity step mirrors no-slip walls
// through (ViscosityStep::no_slip_surface, by id), so that the viscous force
// is the momentum the step actually exchanges; empty for the classic walls.
std::vector<BodyForce> measure_body_forces(const ParticleSet& ps, const NeighborList& nl,
                                           const ParticleProperties& props, const MpsConstants& c,
                                           const std::vector<Vec3>& patches, std::size_t body_count,
                                           std::span<const WallSurfacePoint> no_slip_surface = {});

}  // namespace mpsoil
