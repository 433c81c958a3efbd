#pragma once
// The solver layer's view of the linear-solver module: one SPD solve with
// the scenario's tolerance, iteration cap and preconditioner, keeping the
// preconditioner between calls when asked (the three velocity components
// share one matrix).
#include <memory>
#include <span>

#include "linear/csr_matrix.hpp"
#include "linear/preconditioner.hpp"
#include "solver/step_report.hpp"

namespace mpsoil {

struct LinearSolveSettings {
  double tolerance = 1e-8;  // relative residual ||b - Ax|| / ||b||
  int max_iterations = 2000;
  linear::Preconditioner preconditioner = linear::Preconditioner::jacobi;
};

class SpdSolver {
 public:
  SpdSolver();
  ~SpdSolver();
  SpdSolver(SpdSolver&&) noexcept;
  SpdSolver& operator=(SpdSolver&&) noexcept;

  // x holds the initial guess on entry and the solution on exit.
  SolveStats solve(const linear::CsrMatrix& a, std::span<const double> b, std::span<double> x,
                   const LinearSolveSettings& settings, bool reuse_setup);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mpsoil
