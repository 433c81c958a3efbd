#pragma once
// The force of the fluid on a rigid body, split into its pressure and
// viscous parts [N; N/m in 2-D]. Each scheme measures it its own way
// (SolverScheme::body_forces).
#include "core/vec.hpp"

namespace mpsoil {

struct BodyForce {
  Vec3 pressure{0, 0, 0};
  Vec3 viscous{0, 0, 0};
  Vec3 total() const { return pressure + viscous; }
};

}  // namespace mpsoil
