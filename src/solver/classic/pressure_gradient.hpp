#pragma once
// The pressure-gradient term of the correction step, per fluid particle.
#include <span>
#include <vector>

#include "neighbors/neighbor_list.hpp"
#include "particles/particle_set.hpp"
#include "solver/classic/classic_settings.hpp"
#include "solver/mps_constants.hpp"

namespace mpsoil {

// Writes <grad p>_i for every fluid particle (zero elsewhere), taken against
// p_hat_i = min over the neighbourhood (Koshizuka & Oka 1996), which keeps
// every pair force repulsive:
//   p_hat:     (d/n0) sum_j (p_j - p_hat_i) x_ij w_ij / r_ij^2   (paper Eq. 5)
//   corrected: (1/n0) sum_j (p_j - p_hat_i) C_i x_ij w_ij / r_ij^2 with the
//              corrective matrix C_i = [(1/n0) sum_j w_ij x_ij x_ij^T / r_ij^2]^-1
//              (Khayyer & Gotoh 2011), which makes the gradient of a linear
//              field exact on any particle arrangement, next to walls and in a
//              rearranged packing. Where the neighbourhood is too one-sided
//              for the inverse (det below `correction_threshold` times the
//              lattice value, i.e. at and next to the free surface) the
//              particle keeps C = d I, the plain form.
// Only particles that carry pressure (fluid, wall) enter the sums. With
// `density` given (fluids of different densities) each pair term is
// weighted by rho_i/rho_ij (solver/particle_properties.hpp), so that
// (1/rho_i) times the result is the pair-density gradient sum_j (...)/rho_ij
// that matches the pressure equation's div(grad p / rho); empty: unweighted.
void pressure_gradient(const ParticleSet& ps, const NeighborList& nl, const MpsConstants& c,
                       GradientForm form, double correction_threshold, std::span<const double> density,
                       std::vector<double>& gx, std::vector<double>& gy, std::vector<double>& gz);

}  // namespace mpsoil
