#pragma once
// The one pair loop of every MPS sum: for particle i, visit its listed
// neighbours j with 0 < r_ij < R, with x_ij = x_j - x_i (minimum image on
// periodic axes) and the weight w(r) = R/r - 1 (paper Eq. 3). Operators,
// matrix assembly and force measurement all use it, so the pair set and
// the weight are the same everywhere.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>

#include "core/parallel.hpp"
#include "core/work_split.hpp"
#include "mps/pair_geometry.hpp"
#include "neighbors/neighbor_list.hpp"
#include "particles/particle_set.hpp"

namespace mpsoil {

// Runs row(i, periodic_tag) for every row in parallel; the periodic branch
// is resolved at compile time so the common case has no image test. Each
// call site (each Row type) keeps its own WorkSplit: a pass over the fluid
// rows and one over all rows balance differently (core/work_split.hpp).
template <class Row>
void for_each_row(std::size_t n_rows, const NeighborList& nl, Row&& row) {
  static WorkSplit split;
  const bool periodic = nl.image().any;
  split_for(split, n_rows, n_rows > kParallelMinItems, [&](std::size_t b, std::size_t e) {
    if (periodic) {
      for (std::size_t i = b; i < e; ++i) row(i, std::true_type{});
    } else {
      for (std::size_t i = b; i < e; ++i) row(i, std::false_type{});
    }
  });
}

// What the pair paths need of particle i; no image where !Periodic, so the
// compiler drops the minimum-image test.
template <bool Periodic>
inline PairOrigin pair_origin(const ParticleSet& ps, const NeighborList& nl, std::size_t i, double R) {
  return PairOrigin{ps.x.data(),
                    ps.y.data(),
                    ps.z.data(),
                    ps.x[i],
                    ps.y[i],
                    ps.z[i],
                    R,
                    Periodic ? &nl.image() : nullptr,
                    ps.dimension() == 2};
}

// The pairs come a block at a time from the kernels for this CPU
// (pair_geometry.hpp: roots and divisions four at a time, bit for bit those
// of one at a time). Rows built to about R take the dense kernel and a
// branch per pair here; a radius well inside the row's (3-D r_nd over the
// full rows) takes the packed one, which hands over only the pairs within R.
// Always inlined: the operators' sums must stay in registers (out of line,
// f's accumulators went through memory, a store and a load a pair).
template <bool Periodic, class F>
[[gnu::always_inline]] inline void for_each_pair(const ParticleSet& ps, const NeighborList& nl, std::size_t i,
                                                 double R, F&& f) {
  constexpr double kPackBelow = 0.8;  // R / row radius
  const std::span<const std::uint32_t> row = nl.neighbors_within(i, R);
  const PairOrigin origin = pair_origin<Periodic>(ps, nl, i, R);
  const PairKernels& kernels = pair_kernels();
  PairBlock b;
  if (R < kPackBelow * nl.row_radius(R)) {
    for (std::size_t start = 0; start < row.size(); start += PairBlock::kSize) {
      const int m = static_cast<int>(std::min<std::size_t>(PairBlock::kSize, row.size() - start));
      const int kept = kernels.packed(origin, row.data() + start, m, b);
      for (int k = 0; k < kept; ++k) f(b.j[k], b.dx[k], b.dy[k], b.dz[k], b.r2[k], b.w[k]);
    }
    return;
  }
  const double r2max = R * R;
  for (std::size_t start = 0; start < row.size(); start += PairBlock::kSize) {
    const int m = static_cast<int>(std::min<std::size_t>(PairBlock::kSize, row.size() - start));
    const std::uint32_t* js = row.data() + start;
    kernels.dense(origin, js, m, b);
    for (int k = 0; k < m; ++k) {
      const double r2 = b.r2[k];
      if (r2 < r2max && r2 > 0.0) f(js[k], b.dx[k], b.dy[k], b.dz[k], r2, b.w[k]);
    }
  }
}

// f(j, dx, dy, dz, r2) for the neighbours j of i with 0 < r_ij < R, for
// passes that need no weight: row sizes and neighbour counts, and the
// collision term, whose R is a fraction of the row's radius (the blocks of
// for_each_pair would compute a weight for every entry of the row, where
// this loop reaches the few pairs within R and nothing more).
template <bool Periodic, class F>
inline void for_each_neighbor(const ParticleSet& ps, const NeighborList& nl, std::size_t i, double R, F&& f) {
  const PairOrigin origin = pair_origin<Periodic>(ps, nl, i, R);
  const double r2max = R * R;
  for (const std::uint32_t j : nl.neighbors_within(i, R)) {
    double dx, dy, dz;
    const double r2 = pair_offset(origin, j, dx, dy, dz);
    if (r2 < r2max && r2 > 0.0) f(j, dx, dy, dz, r2);
  }
}

}  // namespace mpsoil
