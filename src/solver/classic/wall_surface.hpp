#pragma once
// Where each wall and dummy particle sits relative to its body's surface:
// its depth below the surface and the unit normal from the wall into the
// fluid. Rigid bodies only translate, so both are fixed at set-up. The
// no-slip viscous term mirrors a fluid particle's velocity through that
// surface (solver/viscosity_step.hpp).
#include <span>
#include <vector>

#include "core/vec.hpp"
#include "geometry/body_spec.hpp"
#include "neighbors/domain.hpp"
#include "particles/particle_set.hpp"

namespace mpsoil {

struct WallSurfacePoint {
  double depth = 0.0;    // distance to the body's surface [m] (lattice walls: 0.5 l0, 1.5 l0, ...)
  Vec3 normal{0, 0, 0};  // unit, pointing from the wall into the fluid; zero where undefined
};

// Indexed by particle id; zero for fluid particles. The surface is the one
// the layers were built from: a solid body's own shape (a box spanning a
// periodic axis has no faces across it), or a container's inside box.
std::vector<WallSurfacePoint> wall_surface_points(std::span<const BodySpec> bodies, int dimension,
                                                  double spacing, const Domain& domain,
                                                  const ParticleSet& ps);

}  // namespace mpsoil
