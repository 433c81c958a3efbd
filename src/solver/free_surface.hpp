#pragma once
// Free-surface detection of the pressure step: which fluid and wall
// particles are held at p = 0 instead of taking a row of the Poisson
// equation.
#include <cstdint>
#include <vector>

#include "neighbors/neighbor_list.hpp"
#include "params/param_spec.hpp"
#include "params/param_values.hpp"
#include "particles/particle_set.hpp"
#include "solver/mps_constants.hpp"

namespace mpsoil {

enum class SurfaceDetection { NumberDensity, NeighborCount, Asymmetry };

// How the free surface is found. Both schemes mark it in the frames; the
// classic one holds p = 0 on it. Its keys are part of [pressure].
struct FreeSurfaceSettings {
  SurfaceDetection detection{};
  double surface_threshold{};    // beta of n < beta n0
  double neighbor_threshold{};   // of the lattice neighbour count
  double asymmetry_threshold{};  // of |sum w x| / (n0 l0)
  double sparse_threshold{};     // of n / n0
};

// The declarations of those keys, and their values from a parsed section.
std::vector<params::ParamSpec> free_surface_params();
FreeSurfaceSettings read_free_surface_settings(const params::ParamValues& section);

// Whether a particle carries pressure (fluid and wall; dummies only
// complete the number density).
inline bool has_pressure(ParticleRole r) { return r != ParticleRole::Dummy; }

// Marks fluid and wall particles of the free surface. Uses
// ps.number_density, which must be current. Returns the count.
//   number_density: n < beta n0 (Koshizuka & Oka 1996);
//   neighbor_count: that, or fewer neighbours than a fraction of the
//     lattice count (Tanaka & Masunaga 2010);
//   asymmetry: n < beta n0 and either a one-sided neighbourhood,
//     |sum_j w_ij x_ij| / (n0 l0) > asymmetry_threshold, or a sparse one,
//     n < sparse_threshold n0 (after Khayyer, Gotoh & Shao 2009). A particle
//     that lies inside the fluid with a thinned but balanced neighbourhood
//     (a droplet that has just landed, a gap in a disordered packing) stays
//     in the Poisson equation instead of becoming a p = 0 hole whose
//     neighbours then push it out.
std::size_t detect_free_surface(const ParticleSet& ps, const NeighborList& nl, const MpsConstants& c,
                                const FreeSurfaceSettings& settings, std::vector<std::uint8_t>& surface);

}  // namespace mpsoil
