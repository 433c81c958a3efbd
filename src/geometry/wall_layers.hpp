#pragma once
// The layer rule shared by every wall builder (geometry/body_builder.hpp,
// geometry/mesh_bodies.hpp): a boundary point at distance d from the surface
// is in layer floor(d / spacing); layers 0 .. wall_layers − 1 are Wall,
// the next dummy_layers are Dummy, deeper points are not generated.
#include <algorithm>
#include <cmath>
#include <optional>

#include "geometry/lattice.hpp"
#include "particles/particle_set.hpp"

namespace mpsoil {

inline std::optional<ParticleRole> layer_role(double d, double spacing, int wall_layers, int dummy_layers) {
  const double q = d / spacing + kLatticeEpsilon;
  if (!(q < static_cast<double>(wall_layers + dummy_layers))) return std::nullopt;
  const int layer = static_cast<int>(std::floor(std::max(q, 0.0)));
  return layer < wall_layers ? ParticleRole::Wall : ParticleRole::Dummy;
}

}  // namespace mpsoil
