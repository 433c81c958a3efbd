#include "solver/linear_solve.hpp"

#include <algorithm>
#include <vector>

#include "linear/pcg.hpp"

namespace mpsoil {

struct SpdSolver::Impl {
  linear::PcgSolver pcg;
  int reuses = 0;            // solves since the last fresh set-up
  int fresh_iterations = 0;  // iterations of the solve right after it
  int last_iterations = 0;
  std::vector<double> x0;  // initial guess of a solve with a carried-over set-up
  // Picks the preconditioner and passes the tolerance on; true if the kind
  // changed (the old set-up is then gone).
  bool configure(const linear::CsrMatrix& a, const LinearSolveSettings& s);
  // Whether solve_remapped must set up afresh, given the kind it uses.
  bool fresh_due(const LinearSolveSettings& s) const {
    // A carried-over hierarchy costs iterations as the particles drift from
    // where its aggregates were formed; rebuild once they grew by half.
    const bool worn = last_iterations > fresh_iterations + std::max(2, fresh_iterations / 2);
    // Only AMG has a set-up worth carrying over (the others' remap is a
    // set-up).
    const bool carries = pcg.settings().preconditioner == linear::Preconditioner::amg;
    return !carries || !pcg.is_setup() || reuses >= s.max_setup_reuse || worn;
  }
};

bool SpdSolver::Impl::configure(const linear::CsrMatrix& a, const LinearSolveSettings& s) {
  linear::SolverSettings ls = pcg.settings();
  const linear::Preconditioner kind = s.preconditioner.value_or(
      a.rows() >= s.amg_min_rows ? linear::Preconditioner::amg : linear::Preconditioner::jacobi);
  const bool changed = ls.preconditioner != kind;
  ls.tolerance = s.tolerance;
  ls.max_iterations = s.max_iterations;
  ls.preconditioner = kind;
  ls.options.amg = s.amg;
  pcg.set_settings(ls);
  return changed;
}

SpdSolver::SpdSolver() : impl_(std::make_unique<Impl>()) {}
SpdSolver::~SpdSolver() = default;
SpdSolver::SpdSolver(SpdSolver&&) noexcept = default;
SpdSolver& SpdSolver::operator=(SpdSolver&&) noexcept = default;

SolveStats SpdSolver::solve(const linear::CsrMatrix& a, std::span<const double> b, std::span<double> x,
                            const LinearSolveSettings& s, bool reuse_setup) {
  const bool changed = impl_->configure(a, s);
  // The matrix changes every step (particles move), so the preconditioner
  // is rebuilt unless the caller solves again with the same matrix.
  if (!reuse_setup || changed || !impl_->pcg.is_setup()) impl_->pcg.setup(a);
  const linear::SolveResult r = impl_->pcg.solve(a, b, x);
  return SolveStats{r.iterations, r.relative_residual, r.converged};
}

SolveStats SpdSolver::solve_remapped(const linear::CsrMatrix& a, std::span<const double> b,
                                     std::span<double> x, const LinearSolveSettings& s,
                                     std::span<const linear::Index> old_of_new) {
  Impl& m = *impl_;
  const bool changed = m.configure(a, s);
  bool fresh = changed || m.fresh_due(s);
  if (fresh) {
    m.pcg.setup(a);
  } else {
    m.x0.assign(x.begin(), x.end());
    m.pcg.remap(a, old_of_new);
  }
  linear::SolveResult r = m.pcg.solve(a, b, x);
  if (!r.converged && !fresh) {
    // Again from the same initial guess with a fresh set-up, so that the
    // result is the one a fresh set-up would have given in the first place.
    std::copy(m.x0.begin(), m.x0.end(), x.begin());
    m.pcg.setup(a);
    fresh = true;
    const linear::SolveResult again = m.pcg.solve(a, b, x);
    r.iterations += again.iterations;
    r.relative_residual = again.relative_residual;
    r.converged = again.converged;
  }
  if (fresh) {
    m.reuses = 0;
    m.fresh_iterations = r.iterations;
  } else {
    ++m.reuses;
  }
  m.last_iterations = r.iterations;
  return SolveStats{r.iterations, r.relative_residual, r.converged};
}

bool SpdSolver::next_solve_is_fresh(const LinearSolveSettings& s) const { return impl_->fresh_due(s); }

}  // namespace mpsoil
