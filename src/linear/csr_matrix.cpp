#include "linear/csr_matrix.hpp"
#include "linear/kernels.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

namespace mpsoil::linear {

CsrMatrix::CsrMatrix(std::size_t rows, std::size_t cols) : rows_(rows), cols_(cols), row_ptr_(rows + 1, 0) {}

CsrMatrix::CsrMatrix(std::size_t rows, std::size_t cols, Buffer<Offset> row_ptr, Buffer<Index> col,
                     Buffer<double> val)
    : rows_(rows), cols_(cols), row_ptr_(std::move(row_ptr)), col_(std::move(col)), val_(std::move(val)) {
  if (row_ptr_.size() != rows_ + 1) throw std::invalid_argument("CsrMatrix: row_ptr must have rows + 1 entries");
  if (row_ptr_.front() != 0 || row_ptr_.back() != col_.size() || col_.size() != val_.size())
    throw std::invalid_argument("CsrMatrix: row_ptr, col and val sizes disagree");
  for (std::size_t i = 0; i < rows_; ++i)
    if (row_ptr_[i + 1] < row_ptr_[i]) throw std::invalid_argument("CsrMatrix: row_ptr is not monotone");
  for (Index c : col_)
    if (c >= cols_) throw std::invalid_argument("CsrMatrix: column index out of range");
}

void CsrMatrix::begin_assembly(std::size_t rows, std::size_t cols) {
  if (cols > std::size_t{0xFFFFFFFFu}) throw std::invalid_argument("CsrMatrix: more than 2^32-1 columns");
  rows_ = rows;
  cols_ = cols;
  row_ptr_.assign(rows + 1, 0);
}

void CsrMatrix::finish_sizes() {
  // Sequential prefix sum: one pass over rows+1 integers costs about a
  // millisecond at 1e6 rows, far below the parallel fill that follows.
  for (std::size_t i = 0; i < rows_; ++i) row_ptr_[i + 1] += row_ptr_[i];
  const std::size_t nnz = row_ptr_[rows_];
  col_.resize(nnz);
  val_.resize(nnz);
}

void CsrMatrix::shrink_rows(std::span<const Offset> used) {
  if (used.size() != rows_) throw std::invalid_argument("shrink_rows: one length per row needed");
  std::size_t first_short = rows_;
  for (std::size_t i = rows_; i-- > 0;) {
    const Offset size = row_ptr_[i + 1] - row_ptr_[i];
    if (used[i] > size) throw std::invalid_argument("shrink_rows: a row grew");
    if (used[i] < size) first_short = i;
  }
  if (first_short == rows_) return;
  // Rows move towards the front, in row order: a row's new place never
  // reaches past its old one, so no row is overwritten before it moves.
  Offset to = row_ptr_[first_short];
  for (std::size_t i = first_short; i < rows_; ++i) {
    const Offset from = row_ptr_[i];
    if (to < from) {
      std::copy(col_.begin() + from, col_.begin() + from + used[i], col_.begin() + to);
      std::copy(val_.begin() + from, val_.begin() + from + used[i], val_.begin() + to);
    }
    row_ptr_[i] = to;
    to += used[i];
  }
  row_ptr_[rows_] = to;
  col_.resize(to);
  val_.resize(to);
}

void CsrMatrix::sort_row(std::span<Index> cols, std::span<double> vals) {
  // Insertion sort in place: rows are short (10-130 entries) and come in
  // runs already in order (the neighbour list is by cell), where it beats
  // std::stable_sort, which also allocated a merge buffer per row (the sort
  // was 7 % of a 2-D dam-break step). Stable, so duplicates keep their fill
  // order (deterministic).
  Index* __restrict col = cols.data();
  double* __restrict val = vals.data();
  const std::size_t e = cols.size();
  for (std::size_t k = 1; k < e; ++k) {
    const Index c = col[k];
    if (col[k - 1] <= c) continue;
    const double v = val[k];
    std::size_t q = k;
    for (; q > 0 && col[q - 1] > c; --q) {
      col[q] = col[q - 1];
      val[q] = val[q - 1];
    }
    col[q] = c;
    val[q] = v;
  }
}

void CsrMatrix::sort_rows() {
  const auto n = static_cast<std::int64_t>(rows_);
  // Balanced by the times of the last sorts (core/work_split.hpp): the
  // rows' disorder, and so their cost, is uneven.
  static WorkSplit split;
  split_for(split, rows_, n > kParallelMinRows, [&](std::size_t first, std::size_t last) {
    for (std::size_t i = first; i < last; ++i) sort_row(row_cols_mut(i), row_vals_mut(i));
  });
}

void CsrMatrix::check_structure() const {
  if (row_ptr_.size() != rows_ + 1 || row_ptr_.front() != 0 || row_ptr_.back() != col_.size() ||
      col_.size() != val_.size())
    throw std::invalid_argument("CsrMatrix: inconsistent array sizes");
  for (std::size_t i = 0; i < rows_; ++i) {
    if (row_ptr_[i + 1] < row_ptr_[i]) throw std::invalid_argument("CsrMatrix: row_ptr is not monotone");
    for (Offset k = row_ptr_[i]; k < row_ptr_[i + 1]; ++k) {
      if (col_[k] >= cols_)
        throw std::invalid_argument("CsrMatrix: row " + std::to_string(i) + " has a column out of range");
      if (k > row_ptr_[i] && col_[k] <= col_[k - 1])
        throw std::invalid_argument("CsrMatrix: row " + std::to_string(i) + " is unsorted or has a duplicate");
    }
  }
}

void CsrMatrix::spmv(std::span<const double> x, std::span<double> y) const {
  if (x.size() != cols_ || y.size() != rows_) throw std::invalid_argument("CsrMatrix::spmv: size mismatch");
  const Offset* __restrict rp = row_ptr_.data();
  const Index* __restrict ci = col_.data();
  const double* __restrict va = val_.data();
  const double* __restrict xp = x.data();
  double* __restrict yp = y.data();
  const auto n = static_cast<std::int64_t>(rows_);
  const auto nnz = static_cast<std::int64_t>(val_.size());
#pragma omp parallel for schedule(static) if (n > kParallelMinRows || nnz > kParallelMinNonzeros)
  for (std::int64_t i = 0; i < n; ++i) {
    yp[i] = row_dot(ci, va, rp[i], rp[i + 1], xp);
  }
}

std::vector<double> CsrMatrix::diagonal() const {
  std::vector<double> d(rows_);
  diagonal(d);
  return d;
}

void CsrMatrix::diagonal(std::span<double> d) const {
  if (rows_ != cols_ || d.size() != rows_)
    throw std::invalid_argument("CsrMatrix::diagonal: not square or bad size");
  const auto n = static_cast<std::int64_t>(rows_);
#pragma omp parallel for schedule(static) if (n > kParallelMinRows)
  for (std::int64_t i = 0; i < n; ++i) {
    const auto c = static_cast<Index>(i);
    const Index* const e = col_.data() + row_ptr_[i + 1];
    // Lower bound by halving with a conditional move: where the diagonal
    // sits in a row is data, and std::lower_bound's branch mispredicted on
    // it (the search was 1 % of a 2-D dam-break step).
    const Index* k = col_.data() + row_ptr_[i];
    for (std::ptrdiff_t len = e - k; len > 1;) {
      const std::ptrdiff_t half = len / 2;
      k = k[half - 1] < c ? k + half : k;
      len -= half;
    }
    k += (k != e && *k < c);
    double v = 0.0;
    for (; k != e && *k == c; ++k) v += val_[static_cast<std::size_t>(k - col_.data())];
    d[static_cast<std::size_t>(i)] = v;
  }
}

std::ptrdiff_t CsrMatrix::find(std::size_t i, std::size_t j) const {
  const auto b = col_.begin() + static_cast<std::ptrdiff_t>(row_ptr_[i]);
  const auto e = col_.begin() + static_cast<std::ptrdiff_t>(row_ptr_[i + 1]);
  const auto it = std::lower_bound(b, e, static_cast<Index>(j));
  if (it == e || *it != j) return -1;
  return it - col_.begin();
}

double CsrMatrix::at(std::size_t i, std::size_t j) const {
  const std::ptrdiff_t k = find(i, j);
  return k < 0 ? 0.0 : val_[static_cast<std::size_t>(k)];
}

bool CsrMatrix::is_symmetric(double rel_tol) const {
  if (rows_ != cols_) return false;
  const auto n = static_cast<std::int64_t>(rows_);
  bool ok = true;
#pragma omp parallel for schedule(static) reduction(&& : ok)
  for (std::int64_t i = 0; i < n; ++i) {
    for (Offset k = row_ptr_[i]; k < row_ptr_[i + 1]; ++k) {
      const double a = val_[k];
      const double b = at(col_[k], static_cast<std::size_t>(i));
      if (std::abs(a - b) > rel_tol * std::max(std::abs(a), std::abs(b))) ok = false;
    }
  }
  return ok;
}

CsrMatrix CsrMatrix::transpose() const {
  CsrMatrix t;
  transpose(t);
  return t;
}

void CsrMatrix::transpose(CsrMatrix& out) const {
  if (&out == this) throw std::invalid_argument("CsrMatrix::transpose: output aliases the input");
  out.begin_assembly(cols_, rows_);
  const std::size_t nnz = col_.size();
  // A stable counting sort by column, in parallel above
  // kParallelMinNonzeros (the AMG restriction P^T after every remap ran on
  // one thread while the other waited): each thread counts the columns of
  // its block of rows, one scan over (column, thread) gives every thread its
  // write position in each column, and the scatter keeps the row order
  // within a column, thread 0's rows before thread 1's. So every transposed
  // row comes out sorted, and the output is the same for any thread count.
  const int threads = nnz > static_cast<std::size_t>(kParallelMinNonzeros) ? omp_get_max_threads() : 1;
  out.col_.resize(nnz);
  out.val_.resize(nnz);
  const std::size_t nc = cols_;
  std::vector<Offset> start(static_cast<std::size_t>(threads) * nc, 0);
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    const auto nt = static_cast<std::size_t>(omp_get_num_threads());
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t b = rows_ * t / nt, e = rows_ * (t + 1) / nt;
    Offset* mine = start.data() + t * nc;
    for (Offset k = row_ptr_[b]; k < row_ptr_[e]; ++k) ++mine[col_[k]];
#pragma omp barrier
#pragma omp single
    {
      Offset running = 0;
      for (std::size_t c = 0; c < nc; ++c) {
        out.row_ptr_[c] = running;
        for (std::size_t u = 0; u < nt; ++u) {
          const Offset n_uc = start[u * nc + c];
          start[u * nc + c] = running;
          running += n_uc;
        }
      }
      out.row_ptr_[nc] = running;
    }
    // implicit barrier: every start known
    for (std::size_t i = b; i < e; ++i) {
      for (Offset k = row_ptr_[i]; k < row_ptr_[i + 1]; ++k) {
        const Offset p = mine[col_[k]]++;
        out.col_[p] = static_cast<Index>(i);
        out.val_[p] = val_[k];
      }
    }
  }
}

std::size_t CsrMatrix::memory_bytes() const {
  return row_ptr_.size() * sizeof(Offset) + col_.size() * sizeof(Index) + val_.size() * sizeof(double);
}

CsrMatrix multiply(const CsrMatrix& a, const CsrMatrix& b) {
  CsrMatrix c;
  multiply(a, b, c);
  return c;
}

void multiply(const CsrMatrix& a, const CsrMatrix& b, CsrMatrix& c) {
  ProductScratch scratch;
  multiply(a, b, c, scratch);
}

void multiply(const CsrMatrix& a, const CsrMatrix& b, CsrMatrix& c, ProductScratch& scratch) {
  if (a.cols() != b.rows()) throw std::invalid_argument("multiply: inner dimensions differ");
  if (&c == &a || &c == &b) throw std::invalid_argument("multiply: output aliases an input");
  const std::size_t m = a.rows();
  const std::size_t nc = b.cols();
  const Offset* __restrict arp = a.row_ptr().data();
  const Index* __restrict aci = a.col().data();
  const double* __restrict ava = a.val().data();
  const Offset* __restrict brp = b.row_ptr().data();
  const Index* __restrict bci = b.col().data();
  const double* __restrict bva = b.val().data();

  // One pass: each thread computes its rows into its own part of the
  // scratch, then the parts are copied into C. The rows are walked once;
  // a symbolic pass that only counted them first was 40 % of the product
  // (the Galerkin products were half of an AMG setup on the 2-D dam break).
  // With the scratch kept by the caller, the parts need no fresh pages.
  c.begin_assembly(m, nc);
  scratch.parts.resize(static_cast<std::size_t>(std::max(1, omp_get_max_threads())));
  for (ProductScratch::Part& part : scratch.parts) part.first = part.last = part.used = 0;
  // Rows by the threads' measured rates (core/work_split.hpp); a thread's
  // marker and accumulator serve its whole range.
  static WorkSplit split;
  split_for(split, m, true, [&](std::size_t first, std::size_t last) {
    ProductScratch::Part& part = scratch.parts[static_cast<std::size_t>(omp_get_thread_num())];
    part.first = first;
    part.last = last;
    // Dense accumulator over B's columns plus the marker (mark[j] == i:
    // column j already seen in row i). Each C_ij is summed in the order of
    // A's row i, whichever thread owns it. Raw restrict pointers: through
    // the vectors the compiler kept the array bases in memory and reloaded
    // them at every entry.
    std::vector<std::int64_t> mark_store(nc, -1);
    std::vector<double> acc_store(nc, 0.0);
    std::int64_t* __restrict mark = mark_store.data();
    double* __restrict acc = acc_store.data();
    // The parts only grow (resizing within them would write every entry
    // first): a row has at most nc entries, so there is room for one
    // before it starts, and it is stored through raw pointers: push_back's
    // capacity check on every entry made the Galerkin products of an AMG
    // set-up measurably slower (bench/bench_linear.cpp, AMG set-up).
    std::vector<Index>& cols = part.cols;
    std::vector<double>& vals = part.vals;
    std::size_t used = 0;
    for (auto i = static_cast<std::int64_t>(first); i < static_cast<std::int64_t>(last); ++i) {
      if (cols.size() < used + nc) {
        cols.resize(std::max(2 * cols.size(), used + nc));
        vals.resize(cols.size());
      }
      Index* __restrict out = cols.data() + used;
      std::size_t q = 0;
      for (Offset ka = arp[i]; ka < arp[i + 1]; ++ka) {
        const Index k = aci[ka];
        const double av = ava[ka];
        for (Offset kb = brp[k]; kb < brp[k + 1]; ++kb) {
          const Index j = bci[kb];
          if (mark[j] != i) {
            mark[j] = i;
            acc[j] = 0.0;
            out[q++] = j;
          }
          acc[j] += av * bva[kb];
        }
      }
      std::sort(out, out + q);
      double* __restrict vout = vals.data() + used;
      for (std::size_t p = 0; p < q; ++p) vout[p] = acc[out[p]];
      used += q;
      c.set_row_size(static_cast<std::size_t>(i), q);
    }
    part.used = used;
  });
  c.finish_sizes();
  const auto parts = static_cast<std::int64_t>(scratch.parts.size());
  const bool parallel_copy = parts > 1 && c.nnz() > static_cast<std::size_t>(kParallelMinNonzeros);
#pragma omp parallel for schedule(static, 1) if (parallel_copy)
  for (std::int64_t t = 0; t < parts; ++t) {
    const ProductScratch::Part& part = scratch.parts[static_cast<std::size_t>(t)];
    if (part.first == part.last) continue;
    const auto used = static_cast<std::ptrdiff_t>(part.used);
    std::copy(part.cols.begin(), part.cols.begin() + used, c.row_cols_mut(part.first).begin());
    std::copy(part.vals.begin(), part.vals.begin() + used, c.row_vals_mut(part.first).begin());
  }
}

}  // namespace mpsoil::linear
