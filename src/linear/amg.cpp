#include "linear/amg.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <stdexcept>

#include "core/error.hpp"
#include "linear/kernels.hpp"

namespace mpsoil::linear {

namespace {

// Largest coarse level factorised densely (8 * n^2 bytes: 72 MB at 3000).
constexpr std::size_t kMaxDenseCoarse = 3000;
// Coarsening that keeps more than this fraction of the unknowns has stalled.
constexpr double kStallRatio = 0.85;
// Chebyshev degree used as the coarsest "solve" when coarsening stalled above
// kMaxDenseCoarse unknowns (never on the MPS matrices, but setup must not fail).
constexpr int kCoarseChebyshevDegree = 8;

// Strong part of the matrix graph, with the matrix values (not the strength
// measure), and the sum of the weak off-diagonal entries of every row, which
// the filtered matrix lumps onto its diagonal.
struct StrongGraph {
  Buffer<Offset> rp;
  Buffer<Index> ci;
  Buffer<double> va;
  Buffer<double> weak_sum;
  Buffer<double> inv_sqrt, smax;
};

// Fills g (its buffers are reused from the previous setup: fresh pages cost
// more than the arithmetic on this VM, see docs/PERFORMANCE.md).
void strength_graph(const CsrMatrix& a, std::span<const double> diag, double theta, StrongGraph& g) {
  const std::size_t n = a.rows();
  const auto rp = a.row_ptr();
  const auto ci = a.col();
  const auto va = a.val();
  g.inv_sqrt.resize(n);
  g.smax.resize(n);
  Buffer<double>& inv_sqrt = g.inv_sqrt;
  Buffer<double>& smax = g.smax;
  const auto nn = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < nn; ++i) inv_sqrt[static_cast<std::size_t>(i)] = 1.0 / std::sqrt(diag[static_cast<std::size_t>(i)]);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < nn; ++i) {
    double m = 0.0;
    for (Offset k = rp[i]; k < rp[i + 1]; ++k)
      if (ci[k] != static_cast<Index>(i)) m = std::max(m, std::abs(va[k]) * inv_sqrt[ci[k]]);
    smax[static_cast<std::size_t>(i)] = m * inv_sqrt[static_cast<std::size_t>(i)];
  }
  // Without branches: whether an entry is strong is data (about half are,
  // in no pattern the predictor learns), and as branches the two passes
  // below were mispredicted at every few entries.
  auto strong = [&](std::size_t i, Offset k) -> bool {
    const Index j = ci[k];
    const double s = std::abs(va[k]) * inv_sqrt[i] * inv_sqrt[j];
    return static_cast<bool>(static_cast<int>(j != i) & static_cast<int>(s > 0.0) &
                             static_cast<int>(s >= theta * smax[i]) & static_cast<int>(s >= theta * smax[j]));
  };
  g.rp.resize(n + 1);
  g.rp[0] = 0;
  g.weak_sum.resize(n);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < nn; ++i) {
    Offset c = 0;
    for (Offset k = rp[i]; k < rp[i + 1]; ++k) c += strong(static_cast<std::size_t>(i), k);
    g.rp[static_cast<std::size_t>(i) + 1] = c;
  }
  for (std::size_t i = 0; i < n; ++i) g.rp[i + 1] += g.rp[i];
  // Every entry is written at the row's next free slot, which advances only
  // past a strong one, so the entries after a row's last strong one land on
  // the slot after the row, which a later row of the same thread then
  // overwrites. Where no later row of the thread has a strong entry (its
  // last row, or only empty rows after it), that slot is another thread's
  // or past the end: those entries go to a spare slot of the thread's own.
  const std::size_t spare = static_cast<std::size_t>(omp_get_max_threads());
  g.ci.resize(g.rp[n] + spare);
  g.va.resize(g.rp[n] + spare);
  auto fill_row = [&](std::size_t i, Offset junk) {
    const Offset end = g.rp[i + 1];
    Offset q = g.rp[i];
    double weak = 0.0;
    for (Offset k = rp[i]; k < rp[i + 1]; ++k) {
      const bool is_strong = strong(i, k);
      const bool is_weak = !is_strong && ci[k] != static_cast<Index>(i);
      const Offset slot = q < end ? q : junk;
      g.ci[slot] = ci[k];
      g.va[slot] = va[k];
      q += is_strong;
      weak = is_weak ? weak + va[k] : weak;
    }
    g.weak_sum[i] = weak;
  };
#pragma omp parallel
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto nt = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t b = n * t / nt, e = n * (t + 1) / nt;
    const Offset own_end = g.rp[e], spare_slot = g.rp[n] + static_cast<Offset>(t);
    for (std::size_t i = b; i < e; ++i) fill_row(i, g.rp[i + 1] < own_end ? g.rp[i + 1] : spare_slot);
  }
}

// Vanek's greedy aggregation. Returns the aggregate of every row and the
// number of aggregates. Every row is aggregated (a row without strong
// connections becomes its own aggregate, so P keeps its mode).
std::vector<Index> aggregate(const StrongGraph& g, std::span<const double> diag, std::size_t& count) {
  const std::size_t n = g.weak_sum.size();
  constexpr Index kNone = 0xFFFFFFFFu;
  std::vector<Index> agg(n, kNone);
  Index next = 0;
  // Phase 1: a row none of whose strong neighbours is taken seeds an
  // aggregate of itself and those neighbours. On a lattice in row order
  // this tiles the domain with near-cubic aggregates.
  for (std::size_t i = 0; i < n; ++i) {
    if (agg[i] != kNone || g.rp[i] == g.rp[i + 1]) continue;
    bool free = true;
    for (Offset k = g.rp[i]; k < g.rp[i + 1] && free; ++k) free = agg[g.ci[k]] == kNone;
    if (!free) continue;
    agg[i] = next;
    for (Offset k = g.rp[i]; k < g.rp[i + 1]; ++k) agg[g.ci[k]] = next;
    ++next;
  }
  // Phase 2: the rest join the phase-1 aggregate of their strongest
  // neighbour (judged on the phase-1 state, so there is no chaining).
  const std::vector<Index> phase1 = agg;
  for (std::size_t i = 0; i < n; ++i) {
    if (agg[i] != kNone) continue;
    double best = 0.0;
    for (Offset k = g.rp[i]; k < g.rp[i + 1]; ++k) {
      const Index j = g.ci[k];
      if (phase1[j] == kNone) continue;
      const double s = std::abs(g.va[k]) / std::sqrt(diag[j]);
      if (s > best) {
        best = s;
        agg[i] = phase1[j];
      }
    }
  }
  // Phase 3: what is left forms aggregates with its free strong neighbours.
  for (std::size_t i = 0; i < n; ++i) {
    if (agg[i] != kNone) continue;
    agg[i] = next;
    for (Offset k = g.rp[i]; k < g.rp[i + 1]; ++k)
      if (agg[g.ci[k]] == kNone) agg[g.ci[k]] = next;
    ++next;
  }
  count = next;
  return agg;
}

// Deterministic start vector for the power iterations: a hash of the index
// mapped to [-1, 1] (rough, so it has a component along the top eigenvector;
// the constant vector would be nearly in the null space).
double start_value(std::size_t i) {
  std::uint64_t z = i + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

// Work vectors of estimate_lambda_max, kept from call to call.
struct LanczosWork {
  std::vector<double> r, z, p, q;
  std::vector<double> alphas, betas;
};

// Largest eigenvalue of D^-1 A for SPD A, from `iterations` steps of
// Jacobi-preconditioned CG on a pseudo-random right-hand side: the CG
// coefficients define the Lanczos tridiagonal matrix, whose largest
// eigenvalue converges to lambda_max much faster than a power iteration (on
// the random two-state viscosity fields, 15 power steps came out more than
// 10 % low, which made the Chebyshev smoother amplify the top modes and the
// V-cycle indefinite). The estimate is still a lower bound, hence the safety
// factor where it is used. matvec(x, y) computes y = A x.
template <class MatVec>
double estimate_lambda_max(std::size_t n, std::span<const double> diag, int iterations, LanczosWork& w,
                           MatVec&& matvec) {
  if (n == 0) return 1.0;
  const int k_max = std::clamp(iterations, 1, static_cast<int>(std::min<std::size_t>(n, 200)));
  w.r.resize(n);
  w.z.resize(n);
  w.p.resize(n);
  w.q.resize(n);
  double* __restrict r = w.r.data();
  double* __restrict z = w.z.data();
  // Not restrict: the matvec reads p and writes q through w's vectors.
  double* p = w.p.data();
  const double* q = w.q.data();
  const double* __restrict d = diag.data();
  const auto nn = static_cast<std::int64_t>(n);
  const bool parallel = nn > kParallelMinRows;
  // The vector passes run on every thread like the matvec (on one they
  // were a tenth of a fine-level setup with the other thread waiting); the
  // sums go by the fixed chunks of kernels.hpp, so the estimate does not
  // depend on the thread count.
  double rz = chunked_sum(n, [&](std::size_t b, std::size_t e) {
    double acc = 0.0;
    for (std::size_t i = b; i < e; ++i) {
      r[i] = start_value(i);
      z[i] = r[i] / d[i];
      p[i] = z[i];
      acc += r[i] * z[i];
    }
    return acc;
  });
  w.alphas.clear();
  w.betas.clear();
  for (int k = 0; k < k_max && rz > 0.0; ++k) {
    matvec(std::span<const double>(w.p), std::span<double>(w.q));
    const double pq = chunked_sum(n, DotChunk{p, q});
    if (!(pq > 0.0)) break;
    const double alpha = rz / pq;
    const double rz_new = chunked_sum(n, [&](std::size_t b, std::size_t e) {
      double acc = 0.0;
      for (std::size_t i = b; i < e; ++i) {
        r[i] -= alpha * q[i];
        z[i] = r[i] / d[i];
        acc += r[i] * z[i];
      }
      return acc;
    });
    const double beta = rz_new / rz;
    w.alphas.push_back(alpha);
    w.betas.push_back(beta);
    rz = rz_new;
    if (!(rz > 0.0)) break;
    team_for<false>(nn, parallel, [&](std::int64_t i) { p[i] = z[i] + beta * p[i]; });
  }
  const std::vector<double>& alphas = w.alphas;
  const std::vector<double>& betas = w.betas;
  const auto m = static_cast<Eigen::Index>(alphas.size());
  if (m == 0) return 1.0;
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(m, m);
  for (Eigen::Index j = 0; j < m; ++j) {
    const auto uj = static_cast<std::size_t>(j);
    t(j, j) = 1.0 / alphas[uj] + (j > 0 ? betas[uj - 1] / alphas[uj - 1] : 0.0);
    if (j + 1 < m) {
      const double off = std::sqrt(betas[uj]) / alphas[uj];
      t(j, j + 1) = off;
      t(j + 1, j) = off;
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(t, Eigen::EigenvaluesOnly);
  const double lambda = es.eigenvalues().maxCoeff();
  return lambda > 0.0 && std::isfinite(lambda) ? lambda : 1.0;
}

// Smoothed prolongator P = (I - w D_f^-1 A_f) P_tent.
void smoothed_prolongator(const StrongGraph& g, std::span<const double> diag, const std::vector<Index>& agg,
                          std::size_t n_agg, double damping, int eigen_iterations, LanczosWork& lanczos,
                          CsrMatrix& p) {
  const std::size_t n = diag.size();
  // Diagonal of the filtered matrix: weak entries lumped on the diagonal,
  // so A_f has A's row sums and the filtered smoothing keeps constants.
  std::vector<double> df(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = diag[i] + g.weak_sum[i];
    df[i] = v > 0.0 ? v : diag[i];
  }
  auto filtered_matvec = [&](std::span<const double> x, std::span<double> y) {
    const auto nn = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < nn; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      double s = df[ui] * x[ui];
      for (Offset k = g.rp[ui]; k < g.rp[ui + 1]; ++k) s += g.va[k] * x[g.ci[k]];
      y[ui] = s;
    }
  };
  const double lambda = estimate_lambda_max(n, df, eigen_iterations, lanczos, filtered_matvec);
  const double w = damping / lambda;

  p.begin_assembly(n, n_agg);
  const auto nn = static_cast<std::int64_t>(n);
  // Row i couples to the aggregates of i and of its strong neighbours (a
  // handful), so a linear scan of the row's own entries dedups them.
#pragma omp parallel
  {
    std::vector<Index> cols;
#pragma omp for schedule(static)
    for (std::int64_t i = 0; i < nn; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      cols.assign(1, agg[ui]);
      for (Offset k = g.rp[ui]; k < g.rp[ui + 1]; ++k) {
        const Index c = agg[g.ci[k]];
        if (std::find(cols.begin(), cols.end(), c) == cols.end()) cols.push_back(c);
      }
      p.set_row_size(ui, cols.size());
    }
  }
  p.finish_sizes();
#pragma omp parallel
  {
    std::vector<Index> cols;
    std::vector<double> vals;
#pragma omp for schedule(static)
    for (std::int64_t i = 0; i < nn; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      cols.assign(1, agg[ui]);
      vals.assign(1, 1.0 - w);  // (1 - w d_f/d_f) on the row's own aggregate
      const double scale = w / df[ui];
      for (Offset k = g.rp[ui]; k < g.rp[ui + 1]; ++k) {
        const Index c = agg[g.ci[k]];
        const auto it = std::find(cols.begin(), cols.end(), c);
        if (it == cols.end()) {
          cols.push_back(c);
          vals.push_back(-scale * g.va[k]);
        } else {
          vals[static_cast<std::size_t>(it - cols.begin())] -= scale * g.va[k];
        }
      }
      auto rc = p.row_cols_mut(ui);
      auto rv = p.row_vals_mut(ui);
      std::copy(cols.begin(), cols.end(), rc.begin());
      std::copy(vals.begin(), vals.end(), rv.begin());
    }
  }
  p.sort_rows();
}

void positive_diagonal(const CsrMatrix& a, std::vector<double>& d, std::size_t level) {
  d.resize(a.rows());
  a.diagonal(d);
  const auto n = static_cast<std::int64_t>(d.size());
  std::int64_t first_bad = n;
#pragma omp parallel for schedule(static) reduction(min : first_bad) if (n > kParallelMinRows)
  for (std::int64_t i = 0; i < n; ++i)
    if (!(d[static_cast<std::size_t>(i)] > 0.0) || !std::isfinite(d[static_cast<std::size_t>(i)]))
      first_bad = std::min(first_bad, i);
  if (first_bad < n)
    throw RuntimeFailure(fmt::format("amg: level {} row {} has diagonal {}; the matrix is not SPD", level,
                                     first_bad, d[static_cast<std::size_t>(first_bad)]));
}

// The V-cycle's matrix passes, in both forms of kernels.hpp (Team: shared by
// the threads of the solve's region). The AMG loops open their region
// whatever the length (no if-clause): a coarse level has few rows, but its
// rows are long.

// out(i, A_i . x) for every row i of `a`, one pass.
template <bool Team, class Out>
void row_pass(const CsrMatrix& a, std::span<const double> x, Out&& out) {
  const Offset* __restrict rp = a.row_ptr().data();
  const Index* __restrict ci = a.col().data();
  const double* __restrict va = a.val().data();
  const double* __restrict xp = x.data();
  team_for<Team>(static_cast<std::int64_t>(a.rows()), true,
                 [&](std::int64_t i) { out(i, row_dot(ci, va, rp[i], rp[i + 1], xp)); });
}

// r <- r - A d (row i reads d, writes only r_i).
template <bool Team>
void residual_update(const CsrMatrix& a, std::span<const double> d, std::span<double> r) {
  double* __restrict rr = r.data();
  row_pass<Team>(a, d, [&](std::int64_t i, double s) { rr[i] -= s; });
}

// r <- b - A x
template <bool Team>
void residual(const CsrMatrix& a, std::span<const double> b, std::span<const double> x, std::span<double> r) {
  const double* __restrict bp = b.data();
  double* __restrict rr = r.data();
  row_pass<Team>(a, x, [&](std::int64_t i, double s) { rr[i] = bp[i] - s; });
}

// x <- x + P y
template <bool Team>
void prolongate_add(const CsrMatrix& p, std::span<const double> y, std::span<double> x) {
  double* __restrict xp = x.data();
  row_pass<Team>(p, y, [&](std::int64_t i, double s) { xp[i] += s; });
}

// y <- R r (restriction). Alone, CsrMatrix::spmv, whose region is opened
// only for a pass long enough (kParallelMinNonzeros).
template <bool Team>
void restrict_to(const CsrMatrix& rm, std::span<const double> r, std::span<double> y) {
  if constexpr (!Team) {
    rm.spmv(r, y);
  } else {
    double* __restrict yp = y.data();
    row_pass<true>(rm, r, [&](std::int64_t i, double s) { yp[i] = s; });
  }
}

}  // namespace

using Clock = std::chrono::steady_clock;

struct AmgPreconditioner::Coarse {
  bool dense = false;
  Eigen::MatrixXd dense_a;  // the coarsest matrix, lower triangle
  Eigen::LLT<Eigen::MatrixXd> llt;
  Eigen::VectorXd v;
};

struct AmgPreconditioner::Work {
  StrongGraph g;
  std::vector<double> diag;
  CsrMatrix ap;  // A P of the Galerkin product
  std::vector<Index> source;  // remap: the old row each new row copies P from
  LanczosWork lanczos;
  ProductScratch product;  // the Galerkin products' per-thread rows
};

AmgPreconditioner::AmgPreconditioner(AmgSettings settings)
    : settings_(settings), coarse_(std::make_unique<Coarse>()), work_(std::make_unique<Work>()) {
  if (!(settings_.strength_threshold >= 0.0 && settings_.strength_threshold <= 1.0))
    throw InputError("amg: strength_threshold must lie in [0, 1]");
  if (settings_.smoother_degree < 1) throw InputError("amg: smoother_degree must be at least 1");
  if (!(settings_.chebyshev_ratio > 1.0)) throw InputError("amg: chebyshev_ratio must exceed 1");
  if (!(settings_.eigen_safety >= 1.0)) throw InputError("amg: eigen_safety must be at least 1");
  if (settings_.max_levels < 1) throw InputError("amg: max_levels must be at least 1");
}

AmgPreconditioner::~AmgPreconditioner() = default;

std::size_t AmgPreconditioner::rows() const { return levels_.empty() ? 0 : levels_.front().a->rows(); }

std::size_t AmgPreconditioner::level_rows(int l) const { return levels_.at(static_cast<std::size_t>(l)).a->rows(); }

double AmgPreconditioner::operator_complexity() const {
  if (levels_.empty() || levels_.front().a->nnz() == 0) return 0.0;
  double total = 0.0;
  for (const Level& lev : levels_) total += static_cast<double>(lev.a->nnz());
  return total / static_cast<double>(levels_.front().a->nnz());
}

std::string AmgPreconditioner::describe() const {
  std::string sizes, prol;
  for (const Level& lev : levels_) {
    sizes += (sizes.empty() ? "" : "/") + std::to_string(lev.a->rows());
    if (lev.p.rows() > 0)
      prol += fmt::format("{}{:.1f}", prol.empty() ? "" : "/", double(lev.p.nnz()) / double(lev.p.rows()));
  }
  return fmt::format("amg: {} levels ({}), operator complexity {:.3f}, P nnz/row {}", levels_.size(), sizes,
                     operator_complexity(), prol.empty() ? "-" : prol);
}

std::size_t AmgPreconditioner::memory_bytes() const {
  std::size_t bytes = 0;
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    const Level& lev = levels_[l];
    if (l > 0) bytes += lev.a_owned.memory_bytes();
    bytes += lev.p.memory_bytes() + lev.r.memory_bytes();
    bytes += (lev.inv_diag.size() + lev.x.size() + lev.b.size() + lev.res.size() + lev.d.size()) *
             sizeof(double);
  }
  bytes += static_cast<std::size_t>(coarse_->llt.matrixLLT().size()) * sizeof(double);
  const StrongGraph& g = work_->g;
  bytes += g.rp.capacity() * sizeof(Offset) + g.ci.capacity() * sizeof(Index) +
           (g.va.capacity() + g.weak_sum.capacity() + g.inv_sqrt.capacity() + g.smax.capacity() +
            work_->diag.capacity()) * sizeof(double) +
           work_->ap.memory_bytes();
  bytes += static_cast<std::size_t>(coarse_->dense_a.size()) * sizeof(double);
  const LanczosWork& lw = work_->lanczos;
  bytes += (lw.r.capacity() + lw.z.capacity() + lw.p.capacity() + lw.q.capacity()) * sizeof(double);
  for (const ProductScratch::Part& part : work_->product.parts)
    bytes += part.cols.capacity() * sizeof(Index) + part.vals.capacity() * sizeof(double);
  return bytes;
}

void AmgPreconditioner::set_inverse_diagonal(Level& lev, const std::vector<double>& diag) {
  const std::size_t n = diag.size();
  lev.inv_diag.resize(n);
  const auto nn = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(static) if (nn > kParallelMinRows)
  for (std::int64_t i = 0; i < nn; ++i)
    lev.inv_diag[static_cast<std::size_t>(i)] = 1.0 / diag[static_cast<std::size_t>(i)];
  lev.res.resize(n);
  lev.d.resize(n);
}

void AmgPreconditioner::build_smoother(Level& lev) const {
  const std::size_t n = lev.a->rows();
  // The coarsening loop leaves the diagonal in inv_diag (not yet inverted)
  // so that it is not extracted twice; update() clears it.
  std::vector<double> diag;
  if (lev.inv_diag.size() == n) diag.swap(lev.inv_diag);
  else positive_diagonal(*lev.a, diag, static_cast<std::size_t>(&lev - levels_.data()));
  lev.lambda_max =
      estimate_lambda_max(n, diag, settings_.eigen_iterations, work_->lanczos,
                          [&](std::span<const double> x, std::span<double> y) { lev.a->spmv(x, y); });
  set_inverse_diagonal(lev, diag);
  if (&lev != levels_.data()) {
    lev.x.resize(n);
    lev.b.resize(n);
  }
}

void AmgPreconditioner::build_coarse() {
  Level& last = levels_.back();
  const std::size_t n = last.a->rows();
  coarse_->dense = n <= kMaxDenseCoarse;
  if (!coarse_->dense) {
    // Drop an old factor with a fresh object (move-assigning a default LLT
    // trips GCC's -Wmaybe-uninitialized on Eigen's members at -O2).
    coarse_ = std::make_unique<Coarse>();
    return;
  }
  // The factorisation reads the lower triangle only: entry (i, j), i > j,
  // gets the mean of a_ij and a_ji, which symmetrises the rounding of the
  // Galerkin product (halving is exact, so this is bitwise the mean of the
  // two). The dense matrix keeps its storage from setup to setup: a fresh
  // one is a fresh mapping, paid in page faults, on the critical path of
  // the solve while the other threads wait.
  Eigen::MatrixXd& m = coarse_->dense_a;
  m.setZero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const auto cols = last.a->row_cols(i);
    const auto vals = last.a->row_vals(i);
    const auto ei = static_cast<Eigen::Index>(i);
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const auto ej = static_cast<Eigen::Index>(cols[k]);
      if (ej == ei)
        m(ei, ei) = vals[k];
      else if (ej < ei)
        m(ei, ej) += 0.5 * vals[k];
      else
        m(ej, ei) += 0.5 * vals[k];
    }
  }
  coarse_->llt.compute(m);
  if (coarse_->llt.info() != Eigen::Success)
    throw RuntimeFailure(fmt::format("amg: coarsest matrix ({} rows) is not positive definite", n));
  coarse_->v.resize(static_cast<Eigen::Index>(n));
}

void AmgPreconditioner::finish_levels() {
  if (!settings_.reuse_memory) *work_ = Work{};
  for (std::size_t l = 0; l + 1 < levels_.size(); ++l) build_smoother(levels_[l]);
  Level& last = levels_.back();
  if (last.a->rows() > kMaxDenseCoarse) {
    build_smoother(last);
  } else if (levels_.size() > 1) {
    last.x.resize(last.a->rows());
    last.b.resize(last.a->rows());
  }
  build_coarse();
}

void AmgPreconditioner::setup(const CsrMatrix& a) {
  if (a.rows() != a.cols()) throw std::invalid_argument("amg: matrix is not square");
  // Levels hold pointers to their own a_owned: reserve so that growing the
  // vector never moves them. Existing levels are reused (their matrices'
  // memory is refilled in place) unless reuse_memory is off.
  if (!settings_.reuse_memory) levels_.clear();
  levels_.reserve(static_cast<std::size_t>(settings_.max_levels));
  if (levels_.empty()) levels_.emplace_back();
  for (Level& lev : levels_) lev.inv_diag.clear();  // stale values must not pass for a fresh diagonal
  levels_[0].a = &a;
  std::size_t nl = 1;
  times_ = SetupTimes{};
  auto t = Clock::now();
  auto lap = [&t](double& acc) {
    const auto now = Clock::now();
    acc += std::chrono::duration<double>(now - t).count();
    t = now;
  };
  Work& w = *work_;
  while (nl < static_cast<std::size_t>(settings_.max_levels)) {
    Level& lev = levels_[nl - 1];
    const std::size_t n = lev.a->rows();
    if (n <= settings_.coarse_size) break;
    positive_diagonal(*lev.a, w.diag, nl - 1);
    strength_graph(*lev.a, w.diag, settings_.strength_threshold, w.g);
    lap(times_.strength);
    std::size_t n_agg = 0;
    const std::vector<Index> agg = aggregate(w.g, w.diag, n_agg);
    lap(times_.aggregation);
    if (n_agg == 0 || static_cast<double>(n_agg) > kStallRatio * static_cast<double>(n)) break;
    smoothed_prolongator(w.g, w.diag, agg, n_agg, settings_.prolongator_damping, settings_.eigen_iterations,
                         w.lanczos, lev.p);
    lev.inv_diag.assign(w.diag.begin(), w.diag.end());  // build_smoother inverts it
    lev.p.transpose(lev.r);
    lap(times_.prolongator);
    if (nl == levels_.size()) levels_.emplace_back();
    Level& next = levels_[nl];
    multiply(*lev.a, lev.p, w.ap, w.product);
    multiply(lev.r, w.ap, next.a_owned, w.product);
    next.a = &next.a_owned;
    ++nl;
    lap(times_.galerkin);
  }
  levels_.resize(nl);
  // The coarsest level has no prolongator; drop what an earlier, deeper
  // hierarchy left there.
  levels_.back().p = CsrMatrix();
  levels_.back().r = CsrMatrix();
  finish_levels();
  lap(times_.smoother);
}

std::string AmgPreconditioner::setup_breakdown() const {
  return fmt::format(
      "strength {:.2f} ms, aggregation {:.2f} ms, prolongator {:.2f} ms, Galerkin {:.2f} ms, "
      "smoothers+coarse {:.2f} ms",
      1e3 * times_.strength, 1e3 * times_.aggregation, 1e3 * times_.prolongator, 1e3 * times_.galerkin,
      1e3 * times_.smoother);
}

void AmgPreconditioner::update(const CsrMatrix& a) {
  if (levels_.empty() || a.rows() != rows() || a.cols() != a.rows()) {
    setup(a);
    return;
  }
  levels_[0].a = &a;
  for (std::size_t l = 0; l + 1 < levels_.size(); ++l) {
    multiply(*levels_[l].a, levels_[l].p, work_->ap, work_->product);
    multiply(levels_[l].r, work_->ap, levels_[l + 1].a_owned, work_->product);
  }
  for (Level& lev : levels_) lev.inv_diag.clear();
  finish_levels();
}

void AmgPreconditioner::remap(const CsrMatrix& a, std::span<const Index> old_of_new) {
  if (levels_.size() < 2 || a.rows() != a.cols() || old_of_new.size() != a.rows()) {
    setup(a);
    return;
  }
  Level& fine = levels_[0];
  const std::size_t n = a.rows();
  const std::size_t old_rows = fine.p.rows();
  // Row i takes the prolongator row of its predecessor. A new row borrows
  // that of its strongest coupled neighbour with a predecessor: left
  // without one, it would be a hole in the coarse space that only the
  // smoother reaches (a few percent of such rows doubled the iterations).
  std::vector<Index>& src = work_->source;
  src.resize(n);
  // The remap runs every step: its passes run on every thread (on one, the
  // other thread waited through them).
  const auto nn = static_cast<std::int64_t>(n);
  const Index* __restrict old = old_of_new.data();
  bool out_of_range = false;
#pragma omp parallel for schedule(static) reduction(|| : out_of_range) if (nn > kParallelMinRows)
  for (std::int64_t i = 0; i < nn; ++i) {
    const Index o = old[i];
    out_of_range = out_of_range || (o != kNewRow && o >= old_rows);
    src[static_cast<std::size_t>(i)] = o;
  }
  if (out_of_range) throw std::invalid_argument("amg: remap to a row the last matrix does not have");
  CsrMatrix& p = work_->ap;  // scratch, swapped with the level's P below
  p.begin_assembly(n, fine.p.cols());
  const Offset* __restrict old_rp = fine.p.row_ptr().data();
#pragma omp parallel for schedule(static) if (nn > kParallelMinRows)
  for (std::int64_t i = 0; i < nn; ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (old[i] == kNewRow) {
      const auto cols = a.row_cols(u);
      const auto vals = a.row_vals(u);
      double best = 0.0;
      for (std::size_t k = 0; k < cols.size(); ++k) {
        const Index j = cols[k];
        if (j == u || old[j] == kNewRow || !(std::abs(vals[k]) > best)) continue;
        best = std::abs(vals[k]);
        src[u] = old[j];
      }
    }
    p.set_row_size(u, src[u] == kNewRow ? 0 : old_rp[src[u] + 1] - old_rp[src[u]]);
  }
  p.finish_sizes();
  const Index* __restrict old_ci = fine.p.col().data();
  const double* __restrict old_va = fine.p.val().data();
#pragma omp parallel for schedule(static) if (nn > kParallelMinRows)
  for (std::int64_t i = 0; i < nn; ++i) {
    const Index o = src[static_cast<std::size_t>(i)];
    if (o == kNewRow) continue;
    // A prolongator row has two or three entries: a loop, not a memmove call.
    Index* __restrict to_c = p.row_cols_mut(static_cast<std::size_t>(i)).data();
    double* __restrict to_v = p.row_vals_mut(static_cast<std::size_t>(i)).data();
    for (Offset k = old_rp[o], q = 0; k < old_rp[o + 1]; ++k, ++q) {
      to_c[q] = old_ci[k];
      to_v[q] = old_va[k];
    }
  }
  std::swap(fine.p, p);
  fine.p.transpose(fine.r);
  fine.a = &a;
  // New diagonal for the Jacobi part of the smoother. lambda_max of D^-1 A
  // is kept: it moves little from one step to the next, and eigen_safety
  // covers that.
  std::vector<double> diag;
  positive_diagonal(a, diag, 0);
  set_inverse_diagonal(fine, diag);
}

void AmgPreconditioner::rebind(const CsrMatrix& a) {
  if (levels_.empty()) throw std::logic_error("amg: rebind before setup");
  if (a.rows() != rows() || a.cols() != a.rows())
    throw std::invalid_argument("amg: rebind to a matrix of another size; call setup");
  levels_[0].a = &a;
}

AmgPreconditioner::ChebyshevInterval AmgPreconditioner::chebyshev_interval(const Level& lev) const {
  // The upper end is raised by eigen_safety because the Lanczos estimate is
  // a lower bound; the lower end only sets which part of the spectrum is
  // damped (the rest is the coarse grid's job).
  const double hi = settings_.eigen_safety * lev.lambda_max;
  const double lo = hi / settings_.chebyshev_ratio;
  return {0.5 * (hi + lo), 0.5 * (hi - lo)};
}

template <bool Team>
void AmgPreconditioner::chebyshev(Level& lev, std::span<const double> b, std::span<double> x, bool zero_guess,
                                  bool want_residual, int degree) {
  // Chebyshev iteration for D^-1 A on [hi/ratio, hi] (Saad, "Iterative
  // methods", Alg. 12.1, with the Jacobi preconditioner).
  const std::size_t n = lev.a->rows();
  // Named copies, not a structured binding: clang 14 (the tsan and fuzz
  // presets) cannot capture a binding in the lambdas below.
  const ChebyshevInterval interval = chebyshev_interval(lev);
  const double theta = interval.theta, delta = interval.delta;
  const double sigma = theta / delta;
  double rho = 1.0 / sigma;
  std::span<double> r(lev.res);
  std::span<double> d(lev.d);
  const double* __restrict dinv = lev.inv_diag.data();
  const auto nn = static_cast<std::int64_t>(n);
  if (zero_guess) {
    team_for<Team>(nn, true, [&](std::int64_t i) {
      const auto u = static_cast<std::size_t>(i);
      r[u] = b[u];
      d[u] = dinv[u] * b[u] / theta;
      x[u] = d[u];
    });
  } else {
    residual<Team>(*lev.a, b, x, r);
    team_for<Team>(nn, true, [&](std::int64_t i) {
      const auto u = static_cast<std::size_t>(i);
      d[u] = dinv[u] * r[u] / theta;
      x[u] += d[u];
    });
  }
  for (int k = 1; k < degree; ++k) {
    residual_update<Team>(*lev.a, d, r);
    const double rho_new = 1.0 / (2.0 * sigma - rho);
    const double c1 = rho_new * rho;
    const double c2 = 2.0 * rho_new / delta;
    team_for<Team>(nn, true, [&](std::int64_t i) {
      const auto u = static_cast<std::size_t>(i);
      d[u] = c1 * d[u] + c2 * dinv[u] * r[u];
      x[u] += d[u];
    });
    rho = rho_new;
  }
  if (want_residual) residual_update<Team>(*lev.a, d, r);
}

template <bool Team>
void AmgPreconditioner::vcycle(std::size_t l, std::span<const double> b, std::span<double> x) {
  Level& lev = levels_[l];
  if (l + 1 == levels_.size()) {
    if (coarse_->dense) {
      // One thread solves; the barrier after it publishes x.
      auto solve = [&] {
        const auto n = static_cast<Eigen::Index>(b.size());
        for (Eigen::Index i = 0; i < n; ++i) coarse_->v[i] = b[static_cast<std::size_t>(i)];
        coarse_->llt.matrixL().solveInPlace(coarse_->v);
        coarse_->llt.matrixU().solveInPlace(coarse_->v);
        for (Eigen::Index i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] = coarse_->v[i];
      };
      if constexpr (Team) {
        team_single(solve);
      } else {
        solve();
      }
    } else {
      chebyshev<Team>(lev, b, x, true, false, kCoarseChebyshevDegree);
    }
    return;
  }
  Level& next = levels_[l + 1];
  if (settings_.smoother_degree == 1 && settings_.fused_degree_one) {
    jacobi_level<Team>(l, b, x);
    return;
  }
  chebyshev<Team>(lev, b, x, true, true, settings_.smoother_degree);
  restrict_to<Team>(lev.r, lev.res, next.b);
  vcycle<Team>(l + 1, next.b, next.x);
  prolongate_add<Team>(lev.p, next.x, x);
  chebyshev<Team>(lev, b, x, false, false, settings_.smoother_degree);
}

template <bool Team>
void AmgPreconditioner::jacobi_level(std::size_t l, std::span<const double> b, std::span<double> x) {
  // chebyshev() of degree 1 before and after the coarse correction, the
  // same arithmetic in fewer passes. The iterate lives in lev.d, which
  // degree 1 does not otherwise need, so the post-smoothing can read it at
  // the neighbours while it writes x: the residual and the update are one
  // pass instead of two with a barrier between, and the pre-smoothing does
  // not copy b into the residual first. Every value is computed by the same
  // expression as in chebyshev(), so the result is bitwise the same.
  Level& lev = levels_[l];
  Level& next = levels_[l + 1];
  const double theta = chebyshev_interval(lev).theta;
  const double* __restrict dinv = lev.inv_diag.data();
  const double* __restrict bp = b.data();
  double* __restrict it = lev.d.data();
  double* __restrict rr = lev.res.data();
  double* __restrict xp = x.data();
  team_for<Team>(static_cast<std::int64_t>(b.size()), true,
                 [&](std::int64_t i) { it[i] = dinv[i] * bp[i] / theta; });
  row_pass<Team>(*lev.a, lev.d, [&](std::int64_t i, double s) { rr[i] = bp[i] - s; });
  restrict_to<Team>(lev.r, lev.res, next.b);
  vcycle<Team>(l + 1, next.b, next.x);
  prolongate_add<Team>(lev.p, next.x, lev.d);
  row_pass<Team>(*lev.a, lev.d,
                 [&](std::int64_t i, double s) { xp[i] = it[i] + dinv[i] * (bp[i] - s) / theta; });
}

void AmgPreconditioner::apply(std::span<const double> r, std::span<double> z) {
  if (levels_.empty()) throw std::logic_error("amg: apply before setup");
  if (r.size() != rows() || z.size() != rows()) throw std::invalid_argument("amg: apply size mismatch");
  vcycle<false>(0, r, z);
}

void AmgPreconditioner::apply_in_team(std::span<const double> r, std::span<double> z) {
  // No throw in a region: the caller (PcgSolver) checked that the sizes
  // match a setup.
  vcycle<true>(0, r, z);
}

}  // namespace mpsoil::linear
