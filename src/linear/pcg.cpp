#include "linear/pcg.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "linear/kernels.hpp"

namespace mpsoil::linear {

namespace {

// r = b - A x; returns r . r (one pass over A, deterministic chunked sum).
double residual_and_norm(const CsrMatrix& a, std::span<const double> b, std::span<const double> x,
                         std::span<double> r) {
  const Offset* __restrict rp = a.row_ptr().data();
  const Index* __restrict ci = a.col().data();
  const double* __restrict va = a.val().data();
  const double* __restrict xp = x.data();
  const double* __restrict bp = b.data();
  double* __restrict rr = r.data();
  return chunked_sum(a.rows(), [&](std::size_t lo, std::size_t hi) {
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
double spmv_dot(const CsrMatrix& a, std::span<const double> p, std::span<double> q) {
  const Offset* __restrict rp = a.row_ptr().data();
  const Index* __restrict ci = a.col().data();
  const double* __restrict va = a.val().data();
  const double* __restrict pp = p.data();
  double* __restrict qp = q.data();
  return chunked_sum(a.rows(), [&](std::size_t lo, std::size_t hi) {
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
double update_xr(double alpha, std::span<const double> p, std::span<const double> q, std::span<double> x,
                 std::span<double> r) {
  const double* __restrict pp = p.data();
  const double* __restrict qp = q.data();
  double* __restrict xp = x.data();
  double* __restrict rp = r.data();
  return chunked_sum(x.size(), [&](std::size_t lo, std::size_t hi) {
    double s = 0.0;
    for (std::size_t i = lo; i < hi; ++i) {
      xp[i] += alpha * pp[i];
      rp[i] -= alpha * qp[i];
      s += rp[i] * rp[i];
    }
    return s;
  });
}

// p = z + beta p
void update_p(double beta, std::span<const double> z, std::span<double> p) {
  const auto n = static_cast<std::int64_t>(p.size());
  const double* __restrict zp = z.data();
  double* __restrict pp = p.data();
#pragma omp parallel for schedule(static) if (n > kParallelMinRows)
  for (std::int64_t i = 0; i < n; ++i) pp[i] = zp[i] + beta * pp[i];
}

bool finite(double v) { return std::isfinite(v); }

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

  SolveResult res;
  const double bnorm = norm2(b);
  if (!finite(bnorm)) {
    res.relative_residual = std::numeric_limits<double>::quiet_NaN();
    return res;
  }
  if (bnorm == 0.0) {
    fill(x, 0.0);
    res.converged = true;
    return res;
  }
  const double tol = settings_.tolerance;
  std::span<double> r(r_), z(z_), p(p_), q(q_);

  double rr = residual_and_norm(a, b, x, r);
  double rel = std::sqrt(rr) / bnorm;
  res.relative_residual = rel;
  if (!finite(rel)) return res;
  if (rel <= tol) {
    res.converged = true;
    return res;
  }
  precond_->apply(r, z);
  double rz = dot(r, z);
  copy(z, p);

  int it = 0;
  while (it < settings_.max_iterations) {
    const double pq = spmv_dot(a, p, q);
    // p.q <= 0 means A (or M) is not positive definite along p: CG cannot go
    // on. NaN lands here too.
    if (!(pq > 0.0) || !finite(pq) || !(rz > 0.0)) break;
    const double alpha = rz / pq;
    rr = update_xr(alpha, p, q, x, r);
    ++it;
    rel = std::sqrt(rr) / bnorm;
    if (!finite(rel)) break;
    if (rel <= tol) {
      // Confirm on the true residual; after many iterations the recursive
      // one can be optimistic. If it was, restart CG from the true residual.
      rr = residual_and_norm(a, b, x, r);
      rel = std::sqrt(rr) / bnorm;
      if (rel <= tol) {
        res.converged = true;
        res.iterations = it;
        res.relative_residual = rel;
        return res;
      }
      precond_->apply(r, z);
      rz = dot(r, z);
      copy(z, p);
      continue;
    }
    precond_->apply(r, z);
    const double rz_new = dot(r, z);
    const double beta = rz_new / rz;
    rz = rz_new;
    update_p(beta, z, p);
  }
  res.iterations = it;
  rr = residual_and_norm(a, b, x, r);
  res.relative_residual = std::sqrt(rr) / bnorm;
  res.converged = finite(res.relative_residual) && res.relative_residual <= tol;
  return res;
}

SolveResult solve_pcg(const CsrMatrix& a, std::span<const double> b, std::span<double> x,
                      const SolverSettings& settings) {
  PcgSolver solver(settings);
  solver.setup(a);
  return solver.solve(a, b, x);
}

}  // namespace mpsoil::linear
