#pragma once
// Particle shifting against the rearrangement of the packing (after Xu,
// Stansby & Laurence 2009 and Lind et al. 2012): each interior fluid
// particle moves a little away from the crowded side of its neighbourhood,
//   dr_i = -D (d/n0) sum_j x_ij w_ij / r_ij^2,   D = coefficient * l0^2,
// which is -D times the gradient of the particle concentration (zero on a
// uniform packing). Velocities are not changed: the shift is a
// redistribution of the particles over the fluid, not a motion of it.
// Free-surface particles do not shift; a particle with a surface
// neighbour shifts only along the surface (the component along the
// outward normal -sum_j w_ij x_ij is removed), so the surface is not
// pushed outward; likewise a particle with a neighbour of another fluid
// material shifts only along the interface (the component along
// sum_{j other} w_ij x_ij is removed), so shifting does not mix materials.
// Wall and dummy particles complete the neighbourhood.
#include <vector>

#include "neighbors/neighbor_list.hpp"
#include "particles/particle_set.hpp"
#include "solver/mps_constants.hpp"
#include "solver/particle_shifting_settings.hpp"

namespace mpsoil {

class ParticleShifting {
 public:
  // `surface` is the free-surface flag of the pressure step. Returns the
  // largest shift [m].
  double apply(ParticleSet& ps, const NeighborList& nl, const MpsConstants& c,
               const ShiftingSettings& settings, const std::vector<std::uint8_t>& surface);
  // Whether apply() moves particle i (and so reads its neighbours): fluid,
  // off the free surface.
  static bool moves(const ParticleSet& ps, const std::vector<std::uint8_t>& surface, std::size_t i) {
    return ps.role[i] == ParticleRole::Fluid && !surface[i];
  }
  // moves() of every particle, as flags (for NeighborList::refilter_near).
  static void moving_rows(const ParticleSet& ps, const std::vector<std::uint8_t>& surface,
                          std::vector<std::uint8_t>& rows);

 private:
  std::vector<double> dx_, dy_, dz_;
};

}  // namespace mpsoil
