#pragma once
// The check after every step: a non-finite position, velocity or pressure,
// or a fluid particle outside the domain (across a non-periodic face),
// stops the run with a NumericalFault that names the particles (their ids,
// sorted, the first ten).
#include <cstdint>

#include "neighbors/domain.hpp"
#include "particles/particle_set.hpp"

namespace mpsoil {

void check_state(const ParticleSet& ps, const Domain& domain, int dimension, std::uint64_t step, double time);

}  // namespace mpsoil
