#include "linear/preconditioner.hpp"
#include "linear/kernels.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <stdexcept>

#include "core/error.hpp"
#include "linear/amg.hpp"

namespace mpsoil::linear {

namespace {

constexpr std::array<Preconditioner, 5> kAll = {Preconditioner::none, Preconditioner::jacobi, Preconditioner::ssor,
                                                Preconditioner::ic0, Preconditioner::amg};

void require_square(const CsrMatrix& a, const char* who) {
  if (a.rows() != a.cols()) throw std::invalid_argument(fmt::format("{}: matrix is not square", who));
}

// Diagonal of A, checked positive (an SPD matrix has a positive diagonal; a
// zero or negative one means the caller assembled something else, and every
// method below would divide by it).
void positive_diagonal(const CsrMatrix& a, std::vector<double>& d, const char* who) {
  d.resize(a.rows());
  a.diagonal(d);
  for (std::size_t i = 0; i < d.size(); ++i)
    if (!(d[i] > 0.0) || !std::isfinite(d[i]))
      throw RuntimeFailure(fmt::format("{}: diagonal entry {} of row {} is not positive; the matrix is not SPD", who,
                                       d[i], i));
}

// Contiguous row blocks for the block-Jacobi split: block b owns rows
// [start[b], start[b+1]).
std::size_t block_count(std::size_t n, int requested) {
  const std::size_t nb =
      requested > 0 ? static_cast<std::size_t>(requested) : static_cast<std::size_t>(omp_get_max_threads());
  return std::clamp<std::size_t>(nb, 1, std::max<std::size_t>(n, 1));
}

std::vector<std::size_t> make_blocks(std::size_t n, int requested) {
  const std::size_t nb = block_count(n, requested);
  std::vector<std::size_t> start(nb + 1);
  for (std::size_t b = 0; b <= nb; ++b) start[b] = n * b / nb;
  return start;
}

// The triangular sweeps below sum their rows with row_dot (csr_matrix.hpp):
// in a sweep row i+1 needs row i's result, so rows cannot overlap as they do
// in an spmv, and one running sum made each row a chain of ~60 dependent
// additions (measured 3-5x slower than an spmv).

class IdentityOp final : public PreconditionerOp {
 public:
  void setup(const CsrMatrix& a) override {
    require_square(a, "none");
    n_ = a.rows();
  }
  void apply(std::span<const double> r, std::span<double> z) override { copy(r, z); }
  std::size_t rows() const override { return n_; }
  Preconditioner kind() const override { return Preconditioner::none; }

 private:
  static void copy(std::span<const double> r, std::span<double> z) {
    const auto n = static_cast<std::int64_t>(r.size());
#pragma omp parallel for schedule(static) if (n > kParallelMinRows)
    for (std::int64_t i = 0; i < n; ++i) z[static_cast<std::size_t>(i)] = r[static_cast<std::size_t>(i)];
  }
  std::size_t n_ = 0;
};

class JacobiOp final : public PreconditionerOp {
 public:
  void setup(const CsrMatrix& a) override {
    require_square(a, "jacobi");
    positive_diagonal(a, inv_diag_, "jacobi");
    for (double& v : inv_diag_) v = 1.0 / v;
  }
  void apply(std::span<const double> r, std::span<double> z) override { scale<false>(r, z); }
  bool supports_team_apply() const override { return true; }
  void apply_in_team(std::span<const double> r, std::span<double> z) override { scale<true>(r, z); }
  std::size_t rows() const override { return inv_diag_.size(); }
  Preconditioner kind() const override { return Preconditioner::jacobi; }
  std::size_t memory_bytes() const override { return inv_diag_.size() * sizeof(double); }

 private:
  template <bool Team>
  void scale(std::span<const double> r, std::span<double> z) const {
    const auto n = static_cast<std::int64_t>(inv_diag_.size());
    const double* __restrict d = inv_diag_.data();
    const double* __restrict rp = r.data();
    double* __restrict zp = z.data();
    team_for<Team>(n, n > kParallelMinRows, [&](std::int64_t i) { zp[i] = d[i] * rp[i]; });
  }
  std::vector<double> inv_diag_;
};

// SSOR(omega) on thread blocks, M_b = (D/w + L_b) (D/w)^-1 (D/w + U_b) up to
// a constant factor (irrelevant to CG). It works on A in place: per row it
// keeps where the in-block lower part starts, where the diagonal is and where
// the in-block upper part ends, so it costs 3 offsets a row instead of a copy
// of A.
class SsorOp final : public PreconditionerOp {
 public:
  explicit SsorOp(const PreconditionerSettings& s) : blocks_requested_(s.blocks), omega_(s.ssor_omega) {
    if (!(omega_ > 0.0 && omega_ < 2.0)) throw InputError("ssor: omega must lie in (0, 2)");
  }
  void setup(const CsrMatrix& a) override {
    require_square(a, "ssor");
    a_ = &a;
    positive_diagonal(a, inv_diag_, "ssor");
    for (double& v : inv_diag_) v = omega_ / v;
    const std::size_t n = a.rows();
    // rebind() runs this every solve: rebuild the block bounds only when the
    // size changed, so a solve allocates nothing.
    if (start_.empty() || start_.back() != n || start_.size() - 1 != block_count(n, blocks_requested_))
      start_ = make_blocks(n, blocks_requested_);
    lo_.resize(n);
    dg_.resize(n);
    hi_.resize(n);
    const auto rp = a.row_ptr();
    const auto ci = a.col();
    const auto nb = static_cast<std::int64_t>(start_.size() - 1);
#pragma omp parallel for schedule(static)
    for (std::int64_t b = 0; b < nb; ++b) {
      const std::size_t b0 = start_[static_cast<std::size_t>(b)], b1 = start_[static_cast<std::size_t>(b) + 1];
      for (std::size_t i = b0; i < b1; ++i) {
        const auto first = ci.begin() + static_cast<std::ptrdiff_t>(rp[i]);
        const auto last = ci.begin() + static_cast<std::ptrdiff_t>(rp[i + 1]);
        lo_[i] = static_cast<Offset>(std::lower_bound(first, last, static_cast<Index>(b0)) - ci.begin());
        dg_[i] = static_cast<Offset>(std::lower_bound(first, last, static_cast<Index>(i)) - ci.begin());
        hi_[i] = static_cast<Offset>(std::lower_bound(first, last, static_cast<Index>(b1)) - ci.begin());
      }
    }
  }
  // The sweep offsets depend on the pattern, and recomputing them costs
  // about one spmv, so a rebind is a setup.
  void rebind(const CsrMatrix& a) override { setup(a); }
  void apply(std::span<const double> r, std::span<double> z) override {
    const Index* __restrict ci = a_->col().data();
    const double* __restrict va = a_->val().data();
    const double* __restrict dinv = inv_diag_.data();
    const auto nb = static_cast<std::int64_t>(start_.size() - 1);
    // (D/w + L)(D/w)^-1(D/w + U) = (1/w)(D + wL) D^-1 (D + wU), which is
    // (2 - w) times the textbook SSOR matrix; scale so that M is the textbook one.
    const double scale = 2.0 - omega_;
#pragma omp parallel for schedule(static)
    for (std::int64_t b = 0; b < nb; ++b) {
      const std::size_t b0 = start_[static_cast<std::size_t>(b)], b1 = start_[static_cast<std::size_t>(b) + 1];
      // Forward: (D/w + L) y = r.
      for (std::size_t i = b0; i < b1; ++i) {
        z[i] = (r[i] - row_dot(ci, va, lo_[i], dg_[i], z.data())) * dinv[i];
      }
      // Backward: (D/w + U) z = (D/w) y  =>  z_i = y_i - (w/d_i) sum_{j>i} a_ij z_j.
      for (std::size_t i = b1; i-- > b0;) {
        const Offset k0 = (dg_[i] < hi_[i] && ci[dg_[i]] == i) ? dg_[i] + 1 : dg_[i];
        z[i] -= row_dot(ci, va, k0, hi_[i], z.data()) * dinv[i];
      }
      if (scale != 1.0)
        for (std::size_t i = b0; i < b1; ++i) z[i] *= scale;
    }
  }
  std::size_t rows() const override { return inv_diag_.size(); }
  Preconditioner kind() const override { return Preconditioner::ssor; }
  std::string describe() const override {
    return fmt::format("ssor: omega {}, {} blocks", omega_, start_.empty() ? 0 : start_.size() - 1);
  }
  std::size_t memory_bytes() const override {
    return inv_diag_.size() * (sizeof(double) + 3 * sizeof(Offset));
  }

 private:
  int blocks_requested_;
  double omega_;
  const CsrMatrix* a_ = nullptr;  // SSOR reads A's values at apply time
  std::vector<double> inv_diag_;
  std::vector<std::size_t> start_;
  std::vector<Offset> lo_, dg_, hi_;
};

// IC(0) on thread blocks: L L^T ~ A_bb with L restricted to the lower pattern
// of A inside each block. MPS matrices are diagonally dominant M-matrices,
// for which IC(0) exists (Meijerink & van der Vorst 1977); a pivot that still
// comes out non-positive (rounding, or a matrix that is not an M-matrix) is
// replaced by the original diagonal and counted, so setup never fails on an
// SPD input.
class Ic0Op final : public PreconditionerOp {
 public:
  explicit Ic0Op(const PreconditionerSettings& s) : blocks_requested_(s.blocks) {}

  void setup(const CsrMatrix& a) override {
    require_square(a, "ic0");
    std::vector<double> d;
    positive_diagonal(a, d, "ic0");
    const std::size_t n = a.rows();
    start_ = make_blocks(n, blocks_requested_);
    const auto rp = a.row_ptr();
    const auto ci = a.col();
    const auto va = a.val();
    // Pattern of L: entries with block_begin <= j < i, then the diagonal last.
    rp_.assign(n + 1, 0);
    const auto nb = static_cast<std::int64_t>(start_.size() - 1);
#pragma omp parallel for schedule(static)
    for (std::int64_t b = 0; b < nb; ++b) {
      const std::size_t b0 = start_[static_cast<std::size_t>(b)], b1 = start_[static_cast<std::size_t>(b) + 1];
      for (std::size_t i = b0; i < b1; ++i) {
        Offset c = 1;
        for (Offset k = rp[i]; k < rp[i + 1]; ++k)
          if (ci[k] >= b0 && ci[k] < i) ++c;
        rp_[i + 1] = c;
      }
    }
    for (std::size_t i = 0; i < n; ++i) rp_[i + 1] += rp_[i];
    ci_.resize(rp_[n]);
    va_.resize(rp_[n]);
    inv_diag_.resize(n);
    std::int64_t fixes = 0;
#pragma omp parallel for schedule(static) reduction(+ : fixes)
    for (std::int64_t b = 0; b < nb; ++b) {
      const std::size_t b0 = start_[static_cast<std::size_t>(b)], b1 = start_[static_cast<std::size_t>(b) + 1];
      // Dense row accumulator over the block's columns: w[k - b0] holds
      // a_ik, then l_ik once computed; zero outside row i's pattern, so the
      // inner sum over row j of L picks exactly pattern(i) n pattern(j).
      std::vector<double> w(b1 - b0, 0.0);
      for (std::size_t i = b0; i < b1; ++i) {
        Offset q = rp_[i];
        for (Offset k = rp[i]; k < rp[i + 1]; ++k) {
          if (ci[k] >= b0 && ci[k] < i) {
            ci_[q++] = ci[k];
            w[ci[k] - b0] = va[k];
          }
        }
        double diag = d[i];
        for (Offset k = rp_[i]; k + 1 < rp_[i + 1]; ++k) {
          const Index j = ci_[k];
          double s = w[j - b0];
          for (Offset m = rp_[j]; m + 1 < rp_[j + 1]; ++m) s -= va_[m] * w[ci_[m] - b0];
          const double lij = s * inv_diag_[j];
          w[j - b0] = lij;
          va_[k] = lij;
          diag -= lij * lij;
        }
        if (!(diag > 1e-14 * d[i]) || !std::isfinite(diag)) {
          diag = d[i];
          ++fixes;
        }
        const double lii = std::sqrt(diag);
        ci_[rp_[i + 1] - 1] = static_cast<Index>(i);
        va_[rp_[i + 1] - 1] = lii;
        inv_diag_[i] = 1.0 / lii;
        for (Offset k = rp_[i]; k + 1 < rp_[i + 1]; ++k) w[ci_[k] - b0] = 0.0;
      }
    }
    pivot_fixes_ = fixes;
    // U = L^T by rows (diagonal first), so the backward solve gathers like
    // the forward one. Scattering by rows of L instead was 3x slower than
    // an spmv: consecutive rows update the same z_j, a chain through memory.
    urp_.assign(n + 1, 0);
    for (Index c : ci_) ++urp_[c + 1];
    for (std::size_t i = 0; i < n; ++i) urp_[i + 1] += urp_[i];
    uci_.resize(ci_.size());
    uva_.resize(va_.size());
    std::vector<Offset> next(urp_.begin(), urp_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      // Row i of L holds columns < i and then i, so U's rows come out with
      // the diagonal first and ascending columns.
      for (Offset k = rp_[i]; k < rp_[i + 1]; ++k) {
        const Offset q = next[ci_[k]]++;
        uci_[q] = static_cast<Index>(i);
        uva_[q] = va_[k];
      }
    }
  }

  void apply(std::span<const double> r, std::span<double> z) override {
    const Offset* __restrict lp = rp_.data();
    const Index* __restrict lc = ci_.data();
    const double* __restrict lv = va_.data();
    const double* __restrict dinv = inv_diag_.data();
    const Offset* __restrict up = urp_.data();
    const Index* __restrict uc = uci_.data();
    const double* __restrict uv = uva_.data();
    double* __restrict zp = z.data();
    const double* __restrict rr = r.data();
    const auto nb = static_cast<std::int64_t>(start_.size() - 1);
#pragma omp parallel for schedule(static)
    for (std::int64_t b = 0; b < nb; ++b) {
      const std::size_t b0 = start_[static_cast<std::size_t>(b)], b1 = start_[static_cast<std::size_t>(b) + 1];
      // L y = r (gather by rows).
      for (std::size_t i = b0; i < b1; ++i) {
        zp[i] = (rr[i] - row_dot(lc, lv, lp[i], lp[i + 1] - 1, zp)) * dinv[i];
      }
      // L^T z = y (gather by rows of U = L^T, last row first; the
      // diagonal is the first entry of each row).
      for (std::size_t i = b1; i-- > b0;)
        zp[i] = (zp[i] - row_dot(uc, uv, up[i] + 1, up[i + 1], zp)) * dinv[i];
    }
  }
  std::size_t rows() const override { return inv_diag_.size(); }
  Preconditioner kind() const override { return Preconditioner::ic0; }
  std::string describe() const override {
    return fmt::format("ic0: {} blocks, {} nonzeros in L, {} pivots replaced", start_.empty() ? 0 : start_.size() - 1,
                       va_.size(), pivot_fixes_);
  }
  std::size_t memory_bytes() const override {
    return (rp_.size() + urp_.size()) * sizeof(Offset) + (ci_.size() + uci_.size()) * sizeof(Index) +
           (va_.size() + uva_.size() + inv_diag_.size()) * sizeof(double);
  }

 private:
  int blocks_requested_;
  std::vector<std::size_t> start_;
  std::vector<Offset> rp_;
  std::vector<Index> ci_;
  std::vector<double> va_;
  std::vector<double> inv_diag_;
  std::vector<Offset> urp_;
  std::vector<Index> uci_;
  std::vector<double> uva_;
  std::int64_t pivot_fixes_ = 0;
};

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

Preconditioner parse_preconditioner(std::string_view name) {
  const std::string s = lower(name);
  if (s == "none" || s == "identity") return Preconditioner::none;
  if (s == "jacobi" || s == "diagonal") return Preconditioner::jacobi;
  if (s == "ssor" || s == "sgs" || s == "symmetric-gauss-seidel") return Preconditioner::ssor;
  if (s == "ic0" || s == "ic" || s == "ichol" || s == "ic(0)") return Preconditioner::ic0;
  if (s == "amg" || s == "multigrid" || s == "sa-amg") return Preconditioner::amg;
  throw InputError(fmt::format("unknown preconditioner '{}'; choose one of none, jacobi, ssor, ic0, amg", name));
}

std::string to_string(Preconditioner p) {
  switch (p) {
    case Preconditioner::none: return "none";
    case Preconditioner::jacobi: return "jacobi";
    case Preconditioner::ssor: return "ssor";
    case Preconditioner::ic0: return "ic0";
    case Preconditioner::amg: return "amg";
  }
  return "unknown";
}

std::span<const Preconditioner> all_preconditioners() { return kAll; }

std::string PreconditionerOp::describe() const { return fmt::format("{}: {} rows", to_string(kind()), rows()); }

std::unique_ptr<PreconditionerOp> make_preconditioner(Preconditioner kind, const PreconditionerSettings& settings) {
  switch (kind) {
    case Preconditioner::none: return std::make_unique<IdentityOp>();
    case Preconditioner::jacobi: return std::make_unique<JacobiOp>();
    case Preconditioner::ssor: return std::make_unique<SsorOp>(settings);
    case Preconditioner::ic0: return std::make_unique<Ic0Op>(settings);
    case Preconditioner::amg: return std::make_unique<AmgPreconditioner>(settings.amg);
  }
  throw std::invalid_argument("make_preconditioner: unknown kind");
}

}  // namespace mpsoil::linear
