#include "linear/pcg.hpp"

#include <omp.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "linear/kernels.hpp"

namespace mpsoil::linear {

namespace {

// The kernels of a solve, in both forms of kernels.hpp. A reduction in a team
// writes its chunk sums to the solver's shared buffers, alternating between
// two (team_chunked_sum); alone, it uses chunked_sum's own.
template <bool Team>
struct Reductions {
  double* parts[2] = {nullptr, nullptr};
  int next = 0;
  template <class F>
  double sum(std::size_t n, F&& f) {
    if constexpr (Team) {
      double* part = parts[next];
      next ^= 1;
      return team_chunked_sum(n, part, f);
    } else {
      return chunked_sum(n, f);
    }
  }
};

// r = b - A x; returns r . r (one pass over A, deterministic chunked sum).
template <bool Team>
double residual_and_norm(Reductions<Team>& red, const CsrMatrix& a, std::span<const double> b,
                         std::span<const double> x, std::span<double> r) {
  const Offset* __restrict rp = a.row_ptr().data();
  const Index* __restrict ci = a.col().data();
  const double* __restrict va = a.val().data();
  const double* __restrict xp = x.data();
  const double* __restrict bp = b.data();
  double* __restrict rr = r.data();
  return red.sum(a.rows(), [&](std::size_t lo, std::size_t hi) {
    double s2 = 0.0;
    for (std::size_t i = lo; i < hi; ++i) {
      const double s = bp[i] - row_dot(ci, va, rp[i], rp[i + 1], xp);
      rr[i] = s;
      s2 += s * s;
    }
    return s2;
  });
}

// q = A p; returns p . q (spmv fused with the dot, so p and q are not read
// a second time).
template <bool Team>
double spmv_dot(Reductions<Team>& red, const CsrMatrix& a, std::span<const double> p, std::span<double> q) {
  const Offset* __restrict rp = a.row_ptr().data();
  const Index* __restrict ci = a.col().data();
  const double* __restrict va = a.val().data();
  const double* __restrict pp = p.data();
  double* __restrict qp = q.data();
  return red.sum(a.rows(), [&](std::size_t lo, std::size_t hi) {
    double d = 0.0;
    for (std::size_t i = lo; i < hi; ++i) {
      const double s = row_dot(ci, va, rp[i], rp[i + 1], pp);
      qp[i] = s;
      d += pp[i] * s;
    }
    return d;
  });
}

// x += alpha p; r -= alpha q; returns r . r.
template <bool Team>
double update_xr(Reductions<Team>& red, double alpha, std::span<const double> p, std::span<const double> q,
                 std::span<double> x, std::span<double> r) {
  const double* __restrict pp = p.data();
  const double* __restrict qp = q.data();
  double* __restrict xp = x.data();
  double* __restrict rp = r.data();
  return red.sum(x.size(), [&](std::size_t lo, std::size_t hi) {
    double s = 0.0;
    for (std::size_t i = lo; i < hi; ++i) {
      xp[i] += alpha * pp[i];
      rp[i] -= alpha * qp[i];
      s += rp[i] * rp[i];
    }
    return s;
  });
}

// x . y, the sum of kernels.hpp's dot().
template <bool Team>
double dot_of(Reductions<Team>& red, std::span<const double> x, std::span<const double> y) {
  return red.sum(x.size(), DotChunk{x.data(), y.data()});
}

// p = z + beta p
template <bool Team>
void update_p(double beta, std::span<const double> z, std::span<double> p) {
  const auto n = static_cast<std::int64_t>(p.size());
  const double* __restrict zp = z.data();
  double* __restrict pp = p.data();
  team_for<Team>(n, n > kParallelMinRows, [&](std::int64_t i) { pp[i] = zp[i] + beta * pp[i]; });
}

template <bool Team>
void apply_preconditioner(PreconditionerOp& m, std::span<const double> r, std::span<double> z) {
  if constexpr (Team) {
    m.apply_in_team(r, z);
  } else {
    m.apply(r, z);
  }
}

bool finite(double v) { return std::isfinite(v); }

// The CG iteration (the contract in pcg.hpp). With Team, every thread of
// the enclosing region runs it with the same arguments; all of them see
// the same reductions, so they take the same branches.
template <bool Team>
SolveResult cg(Reductions<Team>& red, const CsrMatrix& a, PreconditionerOp& m, std::span<const double> b,
               std::span<double> x, std::span<double> r, std::span<double> z, std::span<double> p,
               std::span<double> q, double tol, int max_iterations) {
  SolveResult res;
  const double bnorm = std::sqrt(dot_of(red, b, b));
  if (!finite(bnorm)) {
    res.relative_residual = std::numeric_limits<double>::quiet_NaN();
    return res;
  }
  if (bnorm == 0.0) {
    fill<Team>(x, 0.0);
    res.converged = true;
    return res;
  }
  double rr = residual_and_norm(red, a, b, x, r);
  double rel = std::sqrt(rr) / bnorm;
  res.relative_residual = rel;
  if (!finite(rel)) return res;
  if (rel <= tol) {
    res.converged = true;
    return res;
  }
  apply_preconditioner<Team>(m, r, z);
  double rz = dot_of(red, r, z);
  copy<Team>(z, p);

  int it = 0;
  while (it < max_iterations) {
    const double pq = spmv_dot(red, a, p, q);
    // p.q <= 0 means A (or M) is not positive definite along p: CG cannot go
    // on. NaN lands here too.
    if (!(pq > 0.0) || !finite(pq) || !(rz > 0.0)) break;
    const double alpha = rz / pq;
    rr = update_xr(red, alpha, p, q, x, r);
    ++it;
    rel = std::sqrt(rr) / bnorm;
    if (!finite(rel)) break;
    if (rel <= tol) {
      // Confirm on the true residual; after many iterations the recursive
      // one can be optimistic. If it was, restart CG from the true residual.
      rr = residual_and_norm(red, a, b, x, r);
      rel = std::sqrt(rr) / bnorm;
      if (rel <= tol) {
        res.converged = true;
        res.iterations = it;
        res.relative_residual = rel;
        return res;
      }
      apply_preconditioner<Team>(m, r, z);
      rz = dot_of(red, r, z);
      copy<Team>(z, p);
      continue;
    }
    apply_preconditioner<Team>(m, r, z);
    const double rz_new = dot_of(red, r, z);
    const double beta = rz_new / rz;
    rz = rz_new;
    update_p<Team>(beta, z, p);
  }
  res.iterations = it;
  rr = residual_and_norm(red, a, b, x, r);
  res.relative_residual = std::sqrt(rr) / bnorm;
  res.converged = finite(res.relative_residual) && res.relative_residual <= tol;
  return res;
}

}  // namespace

PcgSolver::PcgSolver(SolverSettings settings) : settings_(settings) {}

void PcgSolver::set_settings(const SolverSettings& settings) {
  // Tolerance and iteration cap do not touch the preconditioner. Keeping it
  // (and its memory) matters: a fresh AMG object every solve page-faults
  // its whole hierarchy in again, which costs more than the set-up's
  // arithmetic on this VM.
  const bool same_preconditioner =
      settings.preconditioner == settings_.preconditioner && settings.options == settings_.options;
  settings_ = settings;
  if (same_preconditioner) return;
  precond_.reset();
  setup_rows_ = kNoSetup;
}

void PcgSolver::setup(const CsrMatrix& a) {
  if (a.rows() != a.cols()) throw std::invalid_argument("PcgSolver::setup: matrix is not square");
  if (!precond_ || precond_->kind() != settings_.preconditioner)
    precond_ = make_preconditioner(settings_.preconditioner, settings_.options);
  setup_rows_ = kNoSetup;  // stays unset if setup throws
  precond_->setup(a);
  setup_rows_ = a.rows();
  ensure_workspace(a.rows());
}

void PcgSolver::update(const CsrMatrix& a) {
  if (!is_setup() || setup_rows_ != a.rows()) {
    setup(a);
    return;
  }
  setup_rows_ = kNoSetup;
  precond_->update(a);
  setup_rows_ = a.rows();
}

void PcgSolver::remap(const CsrMatrix& a, std::span<const Index> old_of_new) {
  if (!is_setup()) {
    setup(a);
    return;
  }
  setup_rows_ = kNoSetup;
  precond_->remap(a, old_of_new);
  setup_rows_ = a.rows();
  ensure_workspace(a.rows());
}

const PreconditionerOp& PcgSolver::preconditioner() const {
  if (!is_setup()) throw std::logic_error("PcgSolver: no preconditioner set up");
  return *precond_;
}

void PcgSolver::ensure_workspace(std::size_t n) {
  // resize() keeps capacity, so alternating sizes do not reallocate either.
  r_.resize(n);
  z_.resize(n);
  p_.resize(n);
  q_.resize(n);
}

SolveResult PcgSolver::solve(const CsrMatrix& a, std::span<const double> b, std::span<double> x) {
  const std::size_t n = a.rows();
  if (a.cols() != n) throw std::invalid_argument("PcgSolver::solve: matrix is not square");
  if (b.size() != n || x.size() != n) throw std::invalid_argument("PcgSolver::solve: vector sizes differ from the matrix");
  if (!is_setup() || setup_rows_ != n) setup(a);
  else precond_->rebind(a);
  ensure_workspace(n);
  std::span<double> r(r_), z(z_), p(p_), q(q_);
  const double tol = settings_.tolerance;
  const int max_it = settings_.max_iterations;
  // One region for the whole solve where the loops are long enough to share
  // and the preconditioner can apply inside it (kernels.hpp); otherwise each
  // kernel decides for itself, as small systems need (they run on one
  // thread).
  const bool team = n > static_cast<std::size_t>(kParallelMinRows) && omp_get_max_threads() > 1 &&
                    precond_->supports_team_apply() && precond_->rows() == n;
  if (!team) {
    Reductions<false> red;
    return cg(red, a, *precond_, b, x, r, z, p, q, tol, max_it);
  }
  SolveResult res;
  parts_.resize(2 * kMaxReductionChunks);
  ThreadTimes times;
  int team_size = 1;
  TeamBarrier barrier(omp_get_max_threads());
  const bool spin = TeamBarrier::spinning_allowed();
#pragma omp parallel
  {
    const int nt = omp_get_num_threads();
    // Loops split by the speeds the last solves measured, unless the team
    // is larger than a WorkSplit handles (then even, as omp for splits).
    // The team barrier needs the team's size; a region given fewer threads
    // than asked for (OMP_DYNAMIC), or told not to spin, uses OpenMP's.
    TeamSplit split{&split_, &times, spin && nt == barrier.threads() ? &barrier : nullptr};
    team_split_of_thread = nt <= WorkSplit::kMaxThreads ? &split : nullptr;
    Reductions<true> red;
    red.parts[0] = parts_.data();
    red.parts[1] = parts_.data() + kMaxReductionChunks;
    const SolveResult mine = cg(red, a, *precond_, b, x, r, z, p, q, tol, max_it);
    team_split_of_thread = nullptr;
    // Every thread holds the same result; one of them hands it out.
    if (omp_get_thread_num() == 0) {
      res = mine;
      team_size = nt;
    }
  }
  times.teach_rates(split_, team_size);
  return res;
}

SolveResult solve_pcg(const CsrMatrix& a, std::span<const double> b, std::span<double> x,
                      const SolverSettings& settings) {
  PcgSolver solver(settings);
  solver.setup(a);
  return solver.solve(a, b, x);
}

}  // namespace mpsoil::linear
