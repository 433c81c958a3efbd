#pragma once
// The wall surface that each wall particle stands for: a vector A n per
// particle, with A = l0^(d-1) per face of the body that the particle lies on
// (first layer only) and n the unit normal from the wall into the fluid.
// The pressure force on a body is then -sum p_j A n_j, the integral of the
// pressure over its wetted surface. (The pair form of the p-hat gradient is
// not a force balance: it counts only p_j - p_hat, and under-counts the
// pressure force on a wall many times over.)
#include <span>
#include <vector>

#include "core/vec.hpp"
#include "geometry/body_spec.hpp"
#include "particles/particle_set.hpp"

namespace mpsoil {

// Indexed by particle id; zero for fluid, dummy and deeper wall particles.
std::vector<Vec3> wall_patches(std::span<const BodySpec> bodies, int dimension, double spacing,
                               const ParticleSet& ps);

}  // namespace mpsoil
