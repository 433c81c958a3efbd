#pragma once
// Cell-linked list for the fixed-radius neighbour search of the MPS kernels.
//
// Space is cut into cubic cells no narrower than the search radius (or half
// of it, with reach 2), so every neighbour of a particle lies in its own cell
// or in the 3^d (5^d) cells around it. build() is a parallel, stable counting
// sort of the particles by linear cell index (x fastest): afterwards the
// particles of one cell occupy one contiguous slot range, and so do the
// cells of one x-row, so a query walks 3^(d-1) (5^(d-1)) contiguous ranges
// instead of single cells.
//
// By default build() also reorders the ParticleSet itself into that order
// (ps.permute), which puts particles that are close in space close in memory:
// the neighbour loops then stream through the SoA arrays instead of jumping
// around them. Callers that keep per-particle arrays of their own apply
// order() to them in the same way.
//
// The grid describes the positions it was built from; rebuild it after moving
// particles. 2-D sets use the same code with one cell along z.
#include <array>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "neighbors/domain.hpp"
#include "particles/particle_set.hpp"

namespace mpsoil {

// Half-open slot range [begin, end) in the grid's cell order.
struct SlotRange {
  std::uint32_t begin = 0;
  std::uint32_t end = 0;
};

// The slot ranges a query has to scan: at most 5 (z) x 5 (y) rows (reach
// 2), and two runs per row where a periodic x axis wraps.
struct NeighborRanges {
  static constexpr int kMax = 50;
  std::array<SlotRange, kMax> range;
  int count = 0;
};

class CellGrid {
 public:
  // Sorts the particles into cells of edge >= cell_size [m]. On the axes that
  // `domain` marks periodic the cells tile [lo, hi) exactly (their edge is
  // period / floor(period / cell_size)); elsewhere they cover the particles'
  // bounding box. With sort_particles the set is reordered into cell order
  // (see order()); the sort is stable, so the result does not depend on the
  // number of threads and re-sorting a sorted set is the identity. If the
  // bounding box would need more than a few cells per
  // particle (a stray particle far away) the cells are enlarged instead of
  // allocating without bound; cell_size() reports the edge actually used.
  // Throws RuntimeFailure on non-finite positions and std::invalid_argument
  // on a bad cell size or domain.
  //
  // With reach 2 the cells are half as wide (edge >= cell_size / 2) and a
  // query scans the 5^d cells around a particle's: they cover the sphere of
  // radius cell_size more tightly than 3^d cells of full width, so a
  // neighbour list build tests fewer candidates (2-D at 3.1 l0: ~60 instead
  // of ~86 for ~30 neighbours; 3-D: ~470 instead of ~800 for ~125).
  void build(ParticleSet& ps, double cell_size, const Domain* domain = nullptr, bool sort_particles = true,
             int reach = 1);

  // Calls f(j, dx, dy, dz, r2) for every particle j != i with r2 < radius^2,
  // where (dx, dy, dz) = x_j - x_i (nearest image on periodic axes) and
  // r2 = dx*dx + dy*dy + dz*dz, evaluated in exactly that order so callers
  // and tests reproduce it bit for bit. Requires radius <= max_radius().
  // Within one row of cells, j comes in increasing slot order, so with a
  // sorted set the visiting order is deterministic and cache-friendly.
  template <class F>
  void for_each_neighbor(const ParticleSet& ps, std::size_t i, double radius, F&& f) const;

  // The cell order of the last build: slot k holds old particle order()[k].
  // With sort_particles this is exactly the permutation passed to
  // ps.permute; without it the set is untouched and slot k refers to
  // particle order()[k] in place.
  const std::vector<std::uint32_t>& order() const { return order_; }
  bool sorted() const { return sorted_; }

  // Largest radius a query may use: the cell edge (the guard may have
  // enlarged it), and on periodic axes half the period, since beyond that a
  // particle would see two images of the same neighbour.
  double max_radius() const { return max_radius_; }
  double cell_size() const { return cell_size_; }
  double requested_cell_size() const { return requested_cell_size_; }
  std::array<int, 3> cell_counts() const { return {ncell_[0], ncell_[1], ncell_[2]}; }
  std::size_t cell_count() const { return cell_start_.empty() ? 0 : cell_start_.size() - 1; }
  std::size_t size() const { return order_.size(); }
  int dimension() const { return dim_; }
  const MinimumImage& image() const { return image_; }

  // Bytes held by the grid, scratch included (capacity, not size).
  std::size_t memory_bytes() const;

  // Slot ranges that contain every possible neighbour of a point at (x, y, z)
  // within max_radius(); for kernels that walk the slots themselves. The
  // ranges depend only on the point's cell, so a kernel walking a sorted set
  // computes cell_coords() per particle and the ranges once per cell.
  NeighborRanges neighbor_ranges(double x, double y, double z) const {
    return neighbor_ranges(cell_coords(x, y, z));
  }
  NeighborRanges neighbor_ranges(const std::array<int, 3>& cell) const;
  std::array<int, 3> cell_coords(double x, double y, double z) const {
    return {cell_coord((x - origin_[0]) * inv_width_[0], 0), cell_coord((y - origin_[1]) * inv_width_[1], 1),
            cell_coord((z - origin_[2]) * inv_width_[2], 2)};
  }
  // Linear cell index (x fastest) of a point, and the slot offsets of the
  // cells: cell c holds slots [cell_start()[c], cell_start()[c + 1]).
  std::size_t cell_index(double x, double y, double z) const {
    const auto c = cell_coords(x, y, z);
    return linear(c[0], c[1], c[2]);
  }
  std::span<const std::uint32_t> cell_start() const { return cell_start_; }
  // Particle index held by slot k.
  std::uint32_t particle_at(std::uint32_t slot) const { return sorted_ ? slot : order_[slot]; }

  // Throws std::invalid_argument if radius is not usable with this grid.
  void check_radius(double radius) const;

 private:
  int cell_coord(double u, int axis) const;
  std::size_t linear(int cx, int cy, int cz) const {
    return static_cast<std::size_t>(cx) +
           static_cast<std::size_t>(ncell_[0]) *
               (static_cast<std::size_t>(cy) + static_cast<std::size_t>(ncell_[1]) * static_cast<std::size_t>(cz));
  }

  int dim_ = 3;
  int reach_ = 1;  // cells a query reaches out on each side
  bool sorted_ = false;
  double requested_cell_size_ = 0.0;
  double cell_size_ = 0.0;   // nominal edge on non-periodic axes
  double max_radius_ = 0.0;
  std::array<double, 3> origin_{0.0, 0.0, 0.0};
  std::array<double, 3> inv_width_{0.0, 0.0, 0.0};  // 1 / cell edge, per axis
  std::array<int, 3> ncell_{1, 1, 1};
  std::array<bool, 3> periodic_{false, false, false};
  MinimumImage image_;

  std::vector<std::uint32_t> cell_start_;  // ncells + 1 slot offsets
  std::vector<std::uint32_t> order_;       // slot -> particle (before the permutation)
  // Scratch kept between builds so that a time step does not reallocate.
  std::vector<std::uint32_t> cell_of_;     // particle -> linear cell
  std::vector<std::uint32_t> histogram_;   // threads x cells
};

// ---------------------------------------------------------------------------

inline int CellGrid::cell_coord(double u, int axis) const {
  const auto a = static_cast<std::size_t>(axis);
  const int n = ncell_[a];
  if (periodic_[a] && (u < 0.0 || u >= static_cast<double>(n))) {
    // A particle that left the box and has not been wrapped yet.
    u -= static_cast<double>(n) * std::floor(u / static_cast<double>(n));
  }
  // Clamping keeps stale or rounded-up coordinates inside the grid (and maps
  // the upper face of a periodic box onto the last cell); `!(u >= 0)` also
  // catches NaN.
  if (!(u >= 0.0)) return 0;
  if (u >= static_cast<double>(n)) return n - 1;
  return static_cast<int>(u);
}

inline NeighborRanges CellGrid::neighbor_ranges(const std::array<int, 3>& cell) const {
  // Distinct cells along one axis, ascending, so that ranges (and therefore
  // neighbour lists) come out in increasing slot order. A periodic axis with
  // at most 2 reach + 1 cells lists each cell once: the cells on both sides
  // would be the same cells twice.
  struct AxisCells {
    std::array<int, 5> c{};
    int n = 0;
  };
  const int reach = reach_;
  const auto axis_cells = [this, reach](int c, int axis) {
    AxisCells out;
    const auto a = static_cast<std::size_t>(axis);
    const int n = ncell_[a];
    if (!periodic_[a] || n <= 2 * reach + 1) {
      const int lo = periodic_[a] ? 0 : (c - reach > 0 ? c - reach : 0);
      const int hi = periodic_[a] ? n - 1 : (c + reach < n ? c + reach : n - 1);
      for (int k = lo; k <= hi; ++k) out.c[static_cast<std::size_t>(out.n++)] = k;
    } else {
      // c - reach .. c + reach wrapped (distinct, as n > 2 reach + 1), ascending.
      for (int k = c - reach; k <= c + reach; ++k) {
        const int cell_k = (k + n) % n;
        int q = out.n++;  // insertion into the ascending list
        for (; q > 0 && out.c[static_cast<std::size_t>(q - 1)] > cell_k; --q)
          out.c[static_cast<std::size_t>(q)] = out.c[static_cast<std::size_t>(q - 1)];
        out.c[static_cast<std::size_t>(q)] = cell_k;
      }
    }
    return out;
  };

  NeighborRanges out;
  const AxisCells cx = axis_cells(cell[0], 0);
  const AxisCells cy = axis_cells(cell[1], 1);
  const AxisCells cz = axis_cells(cell[2], 2);
  // Consecutive x cells of one row are consecutive in slot order: merge them.
  std::array<std::array<int, 2>, 5> runs{};
  int nruns = 0;
  for (int k = 0; k < cx.n; ++k) {
    const int c = cx.c[static_cast<std::size_t>(k)];
    if (nruns > 0 && runs[static_cast<std::size_t>(nruns - 1)][1] + 1 == c) {
      runs[static_cast<std::size_t>(nruns - 1)][1] = c;
    } else {
      runs[static_cast<std::size_t>(nruns++)] = {c, c};
    }
  }
  for (int kz = 0; kz < cz.n; ++kz) {
    for (int ky = 0; ky < cy.n; ++ky) {
      for (int kr = 0; kr < nruns; ++kr) {
        const auto& run = runs[static_cast<std::size_t>(kr)];
        const int yy = cy.c[static_cast<std::size_t>(ky)];
        const int zz = cz.c[static_cast<std::size_t>(kz)];
        const std::uint32_t b = cell_start_[linear(run[0], yy, zz)];
        const std::uint32_t e = cell_start_[linear(run[1], yy, zz) + 1];
        if (b < e) out.range[static_cast<std::size_t>(out.count++)] = {b, e};
      }
    }
  }
  return out;
}

template <class F>
void CellGrid::for_each_neighbor(const ParticleSet& ps, std::size_t i, double radius, F&& f) const {
  check_radius(radius);
  assert(ps.size() == size() && "CellGrid: particle set changed since build()");
  const double r2max = radius * radius;
  const double* px = ps.x.data();
  const double* py = ps.y.data();
  const double* pz = ps.z.data();
  const double xi = px[i], yi = py[i], zi = pz[i];
  const NeighborRanges nr = neighbor_ranges(xi, yi, zi);
  for (int r = 0; r < nr.count; ++r) {
    const SlotRange s = nr.range[static_cast<std::size_t>(r)];
    for (std::uint32_t k = s.begin; k < s.end; ++k) {
      const std::uint32_t j = particle_at(k);
      if (j == i) continue;
      double dx = px[j] - xi;
      double dy = py[j] - yi;
      double dz = pz[j] - zi;
      image_.apply(dx, dy, dz);
      const double r2 = dx * dx + dy * dy + dz * dz;
      if (r2 < r2max) f(static_cast<std::size_t>(j), dx, dy, dz, r2);
    }
  }
}

}  // namespace mpsoil
