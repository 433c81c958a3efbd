#pragma once
// The one pair loop of every MPS sum: for particle i, visit its listed
// neighbours j with 0 < r_ij < R, with x_ij = x_j - x_i (minimum image on
// periodic axes) and the weight w(r) = R/r - 1 (paper Eq. 3). Operators,
// matrix assembly and force measurement all use it, so the pair set and
// the weight are the same everywhere.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "core/parallel.hpp"
#include "neighbors/neighbor_list.hpp"
#include "particles/particle_set.hpp"

namespace mpsoil {

// Runs row(i, periodic_tag) for every particle in parallel; the periodic
// branch is resolved at compile time so the common case has no image test.
template <class Row>
void for_each_row(std::size_t n_rows, const NeighborList& nl, Row&& row) {
  const auto n = static_cast<std::ptrdiff_t>(n_rows);
  if (nl.image().any) {
#pragma omp parallel for schedule(static) if (n_rows > kParallelMinItems)
    for (std::ptrdiff_t i = 0; i < n; ++i) row(static_cast<std::size_t>(i), std::true_type{});
  } else {
#pragma omp parallel for schedule(static) if (n_rows > kParallelMinItems)
    for (std::ptrdiff_t i = 0; i < n; ++i) row(static_cast<std::size_t>(i), std::false_type{});
  }
}

template <bool Periodic, class F>
inline void for_each_pair(const ParticleSet& ps, const NeighborList& nl, std::size_t i, double R, F&& f) {
  const double* px = ps.x.data();
  const double* py = ps.y.data();
  const double* pz = ps.z.data();
  const double xi = px[i], yi = py[i], zi = pz[i];
  const double r2max = R * R;
  const MinimumImage& image = nl.image();
  for (const std::uint32_t j : nl.neighbors_within(i, R)) {
    double dx = px[j] - xi;
    double dy = py[j] - yi;
    double dz = pz[j] - zi;
    if constexpr (Periodic) image.apply(dx, dy, dz);
    const double r2 = dx * dx + dy * dy + dz * dz;
    if (r2 < r2max && r2 > 0.0) f(j, dx, dy, dz, r2, R / std::sqrt(r2) - 1.0);
  }
}

}  // namespace mpsoil
