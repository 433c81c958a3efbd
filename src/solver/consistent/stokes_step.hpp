#pragma once
// The `consistent` scheme (theory §4): one implicit, coupled velocity-pressure
// step of the incompressible viscous flow
//
//   rho (u - u^n)/dt = div(2 eta D(u)) - grad p + rho g,   div u = 0,
//
// in the Galerkin (energy) form on the particles: the velocity minimises
//
//   sum_i V_i [ rho_i |u_i - u_i^n|^2 / (2 dt) + eta_i D_i:D_i - p_i div_i
//               + kappa_i div_i^2 / 2 + stabilisation_i ] - sum_i V_i rho_i g.u_i
//
// with D_i and div_i from the corrected gradient (mps/gradient_stencil.hpp),
// and the pressure follows from the augmented-Lagrangian (Uzawa) update
// p_i <- p_i - kappa_i div_i until the velocity is divergence-free.
//
// Why this form: its natural boundary condition is the traction-free
// surface (-p I + 2 eta D).n = 0 — nothing is imposed at a free surface,
// and the pressure there is whatever the stress needs (p = 2 eta n.D.n),
// not zero; the full viscous stress 2 eta D, not eta grad u, acts
// everywhere; and the pressure is solved with the velocity in every step,
// so a quasi-static viscous body (rho/dt << eta/l0^2) carries its Stokes
// pressure at once. The force on a wall is the reaction of the same
// energy at the wall particles, so the forces on all bodies, gravity and
// inertia balance exactly.
//
// The stabilisation term c_s eta_i sum_j w_ij |u_j - u_i - L_i x_ij|^2 /
// sum_j w_ij |x_ij|^2 vanishes for every linear velocity field and removes
// the zero-energy (hourglass) modes that particle-centred gradients allow.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/vec.hpp"
#include "mps/gradient_stencil.hpp"
#include "neighbors/neighbor_list.hpp"
#include "solver/consistent/consistent_settings.hpp"
#include "solver/consistent/inertial_schur.hpp"
#include "solver/consistent/wall_distance.hpp"
#include "solver/mps_constants.hpp"
#include "solver/particle_properties.hpp"
#include "solver/step_report.hpp"

namespace mpsoil {

struct StokesResult {
  SolveStats velocity;  // the last velocity solve; iterations = all CG iterations of the step
  SolveStats pressure;  // iterations = Uzawa updates; relative_residual = rms(div u) / rate scale
};

// Whether a particle's inertia rho l0^2 / dt is not negligible against its
// viscosity eta (a share above 1e-5; inertial_schur.hpp): what decides the
// inertial pressure update, the density source and shifting.
inline bool inertia_matters(double rho, double eta, double spacing, double dt) {
  const double inertia = rho * spacing * spacing / dt;
  return inertia > 1e-5 * (eta + inertia);
}

// The terms of solids with a stress memory (solver/consistent/stress_memory_step.hpp),
// per particle; both empty for fluids only.
struct SolidTerms {
  // A stress the particle carries into the step, independent of its
  // velocity: the energy gains V prestress : L [Pa].
  std::span<const std::array<double, 9>> prestress;
  // K dt [Pa*s] of a compressible solid: its row has the bulk energy
  // V (K dt div^2 / 2 - p_n div) in place of the divergence constraint, and
  // p = p_n - K dt div; 0: the row is constrained (incompressible).
  std::span<const double> bulk_stiffness;
  // 1 for a particle of such a solid: it keeps its own packing (no density
  // source), as its stress is measured from it.
  std::span<const std::uint8_t> solid;
};

class StokesStep {
 public:
  // Velocity components that are prescribed, per particle: bit c set =
  // component c is given by the particle's (wall) velocity. Fluid particles
  // have none (z in 2-D); no-slip wall particles all; free-slip wall
  // particles their normal component. Wall components no fluid particle
  // sees are fixed regardless.
  static constexpr std::uint8_t kAllFixed = 7;

  // Solves the step: on return ps.v holds u^{n+1} for fluid particles (and
  // the free tangential velocity of free-slip walls), ps.pressure p^{n+1}
  // for fluid particles; positions are not moved. `ps.pressure` on entry is
  // the start value of the pressure iteration (the last step's pressure).
  // `surface`: free-surface flags, where the density source applies
  // (settings.density_relaxation); empty: no source.
  StokesResult solve(ParticleSet& ps, const NeighborList& nl, const ParticleProperties& props,
                     const MpsConstants& c, const Vec3& gravity, double dt,
                     const ConsistentSettings& settings, std::span<const std::uint8_t> fixed_components,
                     const WallDistance& walls, std::span<const Vec3> body_offsets,
                     std::span<const std::uint8_t> surface, const SolidTerms& solid = {});

  // The force of the fluid on every particle of the last solve (zero on
  // fluid particles), split into pressure and viscous parts [N, N/m in 2-D].
  const std::vector<Vec3>& reaction_pressure() const { return reaction_p_; }
  const std::vector<Vec3>& reaction_viscous() const { return reaction_v_; }
  const GradientStencil& stencil() const { return st_; }
  // The velocity gradient of a stencil row at the final velocity of the
  // last solve: L[3 p + b] = d u_p / d x_b.
  const std::array<double, 9>& velocity_gradient(std::size_t row) const { return lgrad_[row]; }

 private:
  // The Morris factors 1 + d_j/d_i of fluid-wall pairs (see pair_scale_).
  void set_wall_factors(const ParticleSet& ps, const MpsConstants& c, const WallDistance& walls,
                        std::span<const Vec3> body_offsets);
  // Rows of particles whose velocity is prescribed: they carry no
  // divergence constraint and no penalty (their pressure stays as it came in).
  void mark_given_rows();
  // Gives every constrained row the largest penalty among its stencil's
  // constrained rows (see solve()).
  void raise_penalties_to_neighbourhood();
  // Pressure updates after which a step that has not converged raises its
  // penalties (raise_penalties_to_neighbourhood).
  static constexpr int kStallUpdates = 20;
  void set_coefficients(const ParticleProperties& props, const MpsConstants& c, double dt,
                        const ConsistentSettings& s, const SolidTerms& solid);
  // y = A u for the quadratic part of the energy (inertia included when
  // `inertia`); also leaves L-derived per-row data (Q, div) for u.
  void apply(std::span<const double> u, std::span<double> y, bool inertia);
  void pressure_rhs(std::span<double> b) const;
  // Whether the pressure update needs the inertial Schur complement.
  bool needs_inertial_schur(const MpsConstants& c, const ParticleProperties& props, double dt) const;
  // The right-hand side of the divergence constraint, per row.
  void set_density_source(const MpsConstants& c, double dt, double relaxation,
                          std::span<const std::uint8_t> surface, std::span<const std::uint8_t> solid);
  void compute_block_jacobi();
  int pcg(std::span<double> u, std::span<const double> b, double tol, int max_it, double& rel_res);
  // Wall reactions of the final velocity, from the q_, s_ and lgrad_ that the
  // last apply of solve() left for it.
  void compute_reactions(const ParticleSet& ps);

  GradientStencil st_;
  std::size_t n_ = 0;
  std::vector<std::uint8_t> fixed_;
  // Per row: V eta, V kappa, stabilisation coefficient, V rho / dt.
  std::vector<double> v_eta_, v_kappa_, stab_, v_rho_dt_;
  std::vector<double> p_;                     // per row, the pressure iterate
  std::vector<std::array<double, 9>> v_prestress_;  // per row, V times the solid's prestress (empty: none)
  std::vector<std::uint8_t> compressible_;          // per row: 1 where the bulk term replaces the constraint
  std::vector<std::uint8_t> given_rows_;            // per row: 1 where the particle's velocity is given
  std::vector<std::array<double, 9>> q_;      // per row, dE/dL
  std::vector<std::array<double, 9>> lgrad_;  // per row, L of the last apply
  std::vector<std::array<double, 3>> s_;      // per pair, the stabilisation force
  // Per pair and component: the relative velocity u_j - u_i enters as
  // m (u_j - u_i). m = 1 but for the prescribed components of a wall
  // neighbour, where m = 1 + d_j/d_i extends the fluid's profile linearly
  // to the wall particle's depth d_j behind the surface (d_i: the fluid
  // particle's distance in front of it).
  std::vector<std::array<double, 3>> pair_scale_;
  std::vector<std::array<double, 9>> jacobi_;  // per particle, inverse diagonal block
  std::vector<double> u_, b_, base_, r_, z_, d_, ad_;
  std::vector<Vec3> reaction_p_, reaction_v_;
  InertialSchur schur_;
  std::vector<double> divergence_, correction_, source_;  // per row
};

}  // namespace mpsoil
