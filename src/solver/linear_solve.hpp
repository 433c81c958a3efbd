#pragma once
// The solver layer's view of the linear-solver module: one SPD solve with
// the scenario's tolerance, iteration cap and preconditioner, keeping the
// preconditioner between calls when asked (the three velocity components
// share one matrix).
#include <memory>
#include <optional>
#include <span>

#include "linear/csr_matrix.hpp"
#include "linear/preconditioner.hpp"
#include "solver/step_report.hpp"

namespace mpsoil {

struct LinearSolveSettings {
  double tolerance = 1e-8;  // relative residual ||b - Ax|| / ||b||
  int max_iterations = 2000;
  // nullopt: automatic, Jacobi for small systems (cheapest per solve with a
  // fresh set-up) and smoothed-aggregation AMG from amg_min_rows unknowns on
  // (iterations independent of size and viscosity contrast); see the linear
  // solver figures in docs/PERFORMANCE.md.
  std::optional<linear::Preconditioner> preconditioner;
  std::size_t amg_min_rows = 20000;  // automatic: AMG from this many unknowns on
  // solve_remapped(): how many solves in a row may carry an earlier set-up
  // over before a fresh one (0: always fresh).
  int max_setup_reuse = 0;
  // Options of the AMG preconditioner, where it is used.
  linear::AmgSettings amg{};
};

// The pressure Poisson matrix is worse conditioned than the viscosity
// matrix (Jacobi-CG needs ~250 iterations at 17k unknowns against ~10 for
// AMG), so AMG pays from fewer unknowns on: the crossover lies between 5k
// and 17k unknowns (bench/bench_linear.cpp, pressure matrices; figures in
// docs/PERFORMANCE.md).
inline constexpr std::size_t kPressureAmgMinRows = 10000;

// Strength threshold of the AMG for the 2-D pressure matrix. The default
// (0.25, chosen on the viscosity matrices with soil-state contrasts) makes
// aggregates of ~13 particles there; 0.35 makes smaller ones and fewer CG
// iterations of the 2-D dam break (0.45 and 0.55 fewer than the default
// too, but more than 0.35). In 3-D it changes little, so 3-D keeps the
// default. Measured with scripts/bench-phases.sh (t_pressure_solve and the
// iterations of log.csv); figures in docs/PERFORMANCE.md.
inline constexpr double kPressureAmgStrength2d = 0.35;

class SpdSolver {
 public:
  SpdSolver();
  ~SpdSolver();
  SpdSolver(SpdSolver&&) noexcept;
  SpdSolver& operator=(SpdSolver&&) noexcept;

  // x holds the initial guess on entry and the solution on exit.
  SolveStats solve(const linear::CsrMatrix& a, std::span<const double> b, std::span<double> x,
                   const LinearSolveSettings& settings, bool reuse_setup);
  // The same for a system over other unknowns than the last solve's (the
  // pressure rows after the particles moved): row i continues row
  // old_of_new[i] of the last system, or is new (linear::kNewRow). The last
  // preconditioner is carried over (PreconditionerOp::remap) instead of
  // rebuilt, up to settings.max_setup_reuse times in a row and while the
  // iterations stay within reach of those after the last fresh set-up; a
  // solve that fails with a carried-over preconditioner is repeated from
  // the same initial guess with a fresh one (the iterations of both are
  // reported). Only AMG is carried over; other preconditioners are set up
  // for every solve, as by solve().
  SolveStats solve_remapped(const linear::CsrMatrix& a, std::span<const double> b, std::span<double> x,
                            const LinearSolveSettings& settings, std::span<const linear::Index> old_of_new);
  // True when the next solve_remapped() with these settings starts from a
  // fresh set-up whatever its matrix: there is none yet, the reuses are
  // used up, the iterations grew, or the preconditioner is not carried
  // over. A solver made anew (a resumed run) starts that way too, so a
  // checkpoint taken at such a point resumes bit for bit.
  bool next_solve_is_fresh(const LinearSolveSettings& settings) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mpsoil
