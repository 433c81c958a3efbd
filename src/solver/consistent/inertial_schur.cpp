#include "solver/consistent/inertial_schur.hpp"

#include <algorithm>
#include <cmath>

namespace mpsoil {

void InertialSchur::build(const GradientStencil& st, std::span<const std::array<double, 3>> pair_scale,
                          std::span<const std::uint8_t> fixed, std::span<const std::uint8_t> given,
                          std::span<const double> mass) {
  using linear::Index;
  const std::size_t rows = st.rows();
  // D M^-1/2: row r holds the divergence coefficients of the free velocity
  // components of its own particle and of its fluid neighbours, column
  // 3 row(p) + c. Wall particles have no mass of their own and are left
  // out: as far as the preconditioner knows, their velocity is given.
  linear::CsrMatrix& d = scaled_divergence_;
  d.begin_assembly(rows, 4 * rows);
#pragma omp parallel for schedule(static) if (rows > 2048)
  for (std::ptrdiff_t sr = 0; sr < static_cast<std::ptrdiff_t>(rows); ++sr) {
    const auto r = static_cast<std::size_t>(sr);
    d.set_row_size(r, 3 * (st.end(r) - st.begin(r) + 1) + 1);
  }
  d.finish_sizes();
  std::vector<linear::Offset> used(rows);
#pragma omp parallel for schedule(static) if (rows > 2048)
  for (std::ptrdiff_t sr = 0; sr < static_cast<std::ptrdiff_t>(rows); ++sr) {
    const auto r = static_cast<std::size_t>(sr);
    const std::size_t i = st.row_particle(r);
    auto cols = d.row_cols_mut(r);
    auto vals = d.row_vals_mut(r);
    std::size_t n = 0;
    std::array<double, 3> own{0.0, 0.0, 0.0};
    for (std::size_t k = st.begin(r); k < st.end(r) && !given[r]; ++k) {
      const std::uint32_t j = st.neighbor(k);
      for (int c = 0; c < 3; ++c) {
        const double coef = pair_scale[k][c] * st.a(k)[c];
        own[c] -= coef;
        const std::uint32_t rj = st.row_of(j);
        if (rj == GradientStencil::kNoRow || (fixed[j] >> c & 1)) continue;
        cols[n] = static_cast<Index>(3 * rj + c);
        vals[n++] = coef / std::sqrt(mass[rj]);
      }
    }
    double norm2 = 0.0;
    for (int c = 0; c < 3; ++c) {
      if (fixed[i] >> c & 1) continue;
      cols[n] = static_cast<Index>(3 * r + c);
      vals[n++] = own[c] / std::sqrt(mass[r]);
      norm2 += own[c] * own[c] / mass[r];
    }
    // A column of the row's own, which adds a relative 1e-8 to the
    // diagonal of S: a closed container full of fluid leaves the constant
    // pressure undetermined, and a particle with no neighbour (spray) has
    // no divergence at all; both rows stay positive definite, at no cost
    // to the other modes.
    cols[n] = static_cast<Index>(3 * rows + r);
    vals[n++] = norm2 > 0.0 ? std::sqrt(1e-8 * norm2) : 1.0 / std::sqrt(mass[r]);
    used[r] = n;
  }
  d.shrink_rows(used);
  d.sort_rows();
  d.transpose(transposed_);
  linear::multiply(d, transposed_, schur_, scratch_);
  solver_.setup(schur_);
}

linear::SolveResult InertialSchur::solve(std::span<const double> div, std::span<double> y) {
  std::fill(y.begin(), y.end(), 0.0);
  return solver_.solve(schur_, div, y);
}

}  // namespace mpsoil
