#pragma once
// The pressure update of the consistent scheme's Uzawa iteration, made
// independent of the size of the domain (Cahouet & Chabard 1988).
//
// The iteration updates the volume-weighted pressure lambda = V p by
//
//   lambda <- lambda - (S_in^-1 + K) div u,
//
// where K = V kappa is the augmented-Lagrangian penalty (stokes_step.hpp)
// and S_in = D M^-1 D^T the Schur complement of the inertia alone: D the
// divergence rows of the fluid particles, M = V rho / dt their mass per
// step. K is the inverse Schur complement of the viscous, local part of the
// operator; S_in^-1 that of the inertial, global part: a pressure Poisson
// equation whose boundary conditions come from D itself (zero flux through
// walls, whose velocity components are fixed; the pressure free at a free
// surface, which has nothing beyond it). With K alone the smooth pressure
// modes of a deep fluid converge at a rate 1 - kappa (l0/H)^2 per update:
// a 40 cm water column at l0 = 10 mm does not build its hydrostatic
// pressure in 40 updates. With both, the update is the inverse of the
// augmented Schur complement S_K^-1 = S_0^-1 + K wherever inertia or
// viscosity dominates, and never larger than it (S_in >= S_0 since the
// whole operator A >= M), so the iteration cannot overshoot.
//
// S_in has the pattern of the stencil's second ring; it is built only when
// some fluid row's inertia rho l0^2 / dt is not negligible against its
// viscosity (a quasi-static soil test has none: there K is the inverse
// already, and the Poisson solve would only cost time).
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "linear/csr_matrix.hpp"
#include "linear/pcg.hpp"
#include "mps/gradient_stencil.hpp"

namespace mpsoil {

class InertialSchur {
 public:
  // Builds S_in for the stencil's fluid rows. `pair_scale` and `fixed` as
  // in StokesStep; `given` per row: 1 where the particle's velocity is
  // given (no constraint, so the row stays out of the coupling, as a
  // wall's); `mass` the inertia V rho / dt per row.
  void build(const GradientStencil& st, std::span<const std::array<double, 3>> pair_scale,
             std::span<const std::uint8_t> fixed, std::span<const std::uint8_t> given,
             std::span<const double> mass);
  // y = S_in^-1 div (approximately: block-Jacobi IC(0) CG to `tolerance`).
  linear::SolveResult solve(std::span<const double> div, std::span<double> y);

  static constexpr double kTolerance = 1e-3;

 private:
  linear::CsrMatrix scaled_divergence_, transposed_, schur_;
  linear::ProductScratch scratch_;
  // Block-Jacobi IC(0) in a fixed number of blocks (so that the result
  // does not depend on the thread count). On the 2-D dam break at 12,800
  // fluid particles it needed 49 CG iterations a solve where the project's
  // smoothed-aggregation AMG needed 147 (coarse size 100 or 800; 153 at a
  // strength threshold of 0.08, 62 with a degree-3 smoother, each slower
  // than IC(0) in time): S spans the second ring and has off-diagonal
  // entries of both signs, which the aggregation's strength measure does
  // not suit.
  linear::PcgSolver solver_{linear::SolverSettings{.tolerance = kTolerance,
                                                   .max_iterations = 200,
                                                   .preconditioner = linear::Preconditioner::ic0,
                                                   .options = {.blocks = 8}}};
};

}  // namespace mpsoil
