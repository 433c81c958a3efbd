#pragma once
// Predictor of the semi-implicit MPS step: u* = u + dt (g + (1/rho) div(eta grad u)),
// with the viscous term in the Laplacian form of paper Eq. 2 (SPEC §3) and a
// pair viscosity eta_ij. Explicit (forward Euler) or implicit (backward
// Euler: one SPD solve per velocity component) — implicit is what makes the
// stiff soil affordable (SPEC §4.1).
#include <span>

#include "linear/csr_matrix.hpp"
#include "neighbors/neighbor_list.hpp"
#include "solver/linear_solve.hpp"
#include "solver/mps_constants.hpp"
#include "solver/particle_properties.hpp"
#include "solver/step_report.hpp"

namespace mpsoil {

// The viscosity of the pair (i, j): the harmonic mean for two fluid
// particles (it keeps the flux continuous across a jump in viscosity, which
// gives the exact piecewise-linear Couette profile of two layers), and the
// fluid's own for a fluid-wall pair.
inline double pair_viscosity(double eta_i, double eta_j, bool j_is_fluid) {
  if (!j_is_fluid) return eta_i;
  const double s = eta_i + eta_j;
  return s > 0.0 ? 2.0 * eta_i * eta_j / s : 0.0;
}

// Forward Euler stability bound of the MPS viscous term: rho l0^2/(2 d eta).
double explicit_viscosity_limit(const MpsConstants& c, double density, double viscosity);

class ViscosityStep {
 public:
  // Updates the fluid velocities in `ps` from u^n to u*. Walls keep their
  // (prescribed) velocities and act as Dirichlet values where no-slip.
  SolveStats apply(ParticleSet& ps, const NeighborList& nl, const ParticleProperties& props, const MpsConstants& c,
                   const Vec3& gravity, double dt, bool implicit, const LinearSolveSettings& solve);

 private:
  void apply_explicit(ParticleSet& ps, const NeighborList& nl, const ParticleProperties& props, const MpsConstants& c,
                      const Vec3& gravity, double dt);
  SolveStats apply_implicit(ParticleSet& ps, const NeighborList& nl, const ParticleProperties& props,
                            const MpsConstants& c, const Vec3& gravity, double dt, const LinearSolveSettings& solve);

  linear::CsrMatrix matrix_;
  SpdSolver solver_;
  std::vector<std::uint32_t> row_of_;   // particle -> row, or kNoRow
  std::vector<std::uint32_t> particle_of_;  // row -> particle
  std::vector<double> rhs_, sol_;
  std::vector<double> ax_, ay_, az_;
};

}  // namespace mpsoil
