#include "solver/linear_solve.hpp"

#include "linear/pcg.hpp"

namespace mpsoil {

struct SpdSolver::Impl {
  linear::PcgSolver pcg;
};

SpdSolver::SpdSolver() : impl_(std::make_unique<Impl>()) {}
SpdSolver::~SpdSolver() = default;
SpdSolver::SpdSolver(SpdSolver&&) noexcept = default;
SpdSolver& SpdSolver::operator=(SpdSolver&&) noexcept = default;

SolveStats SpdSolver::solve(const linear::CsrMatrix& a, std::span<const double> b, std::span<double> x,
                            const LinearSolveSettings& s, bool reuse_setup) {
  linear::SolverSettings ls = impl_->pcg.settings();
  const linear::Preconditioner kind = s.preconditioner.value_or(
      a.rows() >= s.amg_min_rows ? linear::Preconditioner::amg : linear::Preconditioner::jacobi);
  const bool changed = ls.preconditioner != kind;
  ls.tolerance = s.tolerance;
  ls.max_iterations = s.max_iterations;
  ls.preconditioner = kind;
  impl_->pcg.set_settings(ls);
  // The matrix changes every step (particles move), so the preconditioner
  // is rebuilt unless the caller solves again with the same matrix.
  if (!reuse_setup || changed || !impl_->pcg.is_setup()) impl_->pcg.setup(a);
  const linear::SolveResult r = impl_->pcg.solve(a, b, x);
  return SolveStats{r.iterations, r.relative_residual, r.converged};
}

}  // namespace mpsoil
