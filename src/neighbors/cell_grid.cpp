#include "neighbors/cell_grid.hpp"

#include <omp.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "core/error.hpp"

namespace mpsoil {

namespace {

// Below this many particles a parallel region costs more than it saves.
constexpr std::size_t kParallelThreshold = 8192;

// The grid never holds more than this many cells per particle (plus a small
// constant so that tiny sets still get a useful grid). Sized so that the
// per-thread histograms stay a small fraction of the particle arrays.
constexpr double kMaxCellsPerParticle = 4.0;
constexpr double kMinCellBudget = 64.0;

// [begin, end) of chunk t when n items are split into nt contiguous chunks.
inline std::size_t chunk_begin(std::size_t n, int t, int nt) {
  return n * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt);
}

}  // namespace

void CellGrid::check_radius(double radius) const {
  if (!(radius > 0.0) || radius > max_radius_) {
    throw std::invalid_argument(fmt::format(
        "CellGrid: search radius {} is not in (0, {}] (cell edge {}, and half the period on periodic axes)", radius,
        max_radius_, cell_size_));
  }
}

std::size_t CellGrid::memory_bytes() const {
  return (cell_start_.capacity() + order_.capacity() + cell_of_.capacity() + histogram_.capacity()) *
         sizeof(std::uint32_t);
}

void CellGrid::build(ParticleSet& ps, double cell_size, const Domain* domain, bool sort_particles, int reach) {
  if (!(cell_size > 0.0) || !std::isfinite(cell_size)) {
    throw std::invalid_argument(fmt::format("CellGrid: cell size must be positive and finite, got {}", cell_size));
  }
  if (reach != 1 && reach != 2) throw std::invalid_argument(fmt::format("CellGrid: reach must be 1 or 2, got {}", reach));
  const std::size_t n = ps.size();
  if (n >= std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("CellGrid: more particles than 32-bit indices can address");
  }
  // Everything that can throw is checked before any member changes, so a
  // failed build leaves the previous grid intact.
  const int dim = ps.dimension();
  std::array<bool, 3> periodic{false, false, false};
  Domain dom;
  if (domain != nullptr) {
    dom = *domain;
    for (int a = 0; a < dim; ++a) {
      const auto k = static_cast<std::size_t>(a);
      periodic[k] = dom.periodic[k];
      if (periodic[k] && !(dom.period(a) > 0.0 && std::isfinite(dom.period(a)))) {
        throw std::invalid_argument(fmt::format("CellGrid: periodic axis {} needs hi > lo, got [{}, {}]", a,
                                                dom.lo[k], dom.hi[k]));
      }
    }
    // A 2-D set has no z extent to wrap.
    if (dim == 2) dom.periodic[2] = false;
  } else {
    dom.periodic = {false, false, false};
  }

  // --- Bounding box (parallel reduction), which also rejects NaN/inf: a
  // non-finite coordinate would otherwise become an undefined cell index.
  const double* px = ps.x.data();
  const double* py = ps.y.data();
  const double* pz = ps.z.data();
  const auto sn = static_cast<std::ptrdiff_t>(n);
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, z0 = x0;
  double x1 = -x0, y1 = -x0, z1 = -x0;
  int bad = 0;
#pragma omp parallel for schedule(static) if (n > kParallelThreshold) \
    reduction(min : x0, y0, z0) reduction(max : x1, y1, z1) reduction(| : bad)
  for (std::ptrdiff_t i = 0; i < sn; ++i) {
    const double xi = px[i], yi = py[i], zi = pz[i];
    bad |= static_cast<int>(!std::isfinite(xi) || !std::isfinite(yi) || !std::isfinite(zi));
    x0 = std::min(x0, xi);
    x1 = std::max(x1, xi);
    y0 = std::min(y0, yi);
    y1 = std::max(y1, yi);
    z0 = std::min(z0, zi);
    z1 = std::max(z1, zi);
  }
  if (bad != 0) throw RuntimeFailure("CellGrid: a particle has a non-finite position");
  dim_ = dim;
  reach_ = reach;
  requested_cell_size_ = cell_size;
  sorted_ = false;
  periodic_ = periodic;
  image_ = MinimumImage(dom);
  if (n == 0) x0 = y0 = z0 = x1 = y1 = z1 = 0.0;
  const std::array<double, 3> bmin{x0, y0, z0};
  const std::array<double, 3> bmax{x1, y1, z1};

  // --- Cell edge. Cells are made a few ulps wider than asked for: computing
  // a cell coordinate (x - origin) / edge rounds, and without the margin two
  // particles a hair closer than the radius could land two cells apart and be
  // missed. The margin is a bound on that rounding, relative to the largest
  // coordinate measured in cells.
  double max_abs = 0.0;
  for (int a = 0; a < dim_; ++a) {
    const auto k = static_cast<std::size_t>(a);
    max_abs = std::max({max_abs, std::abs(bmin[k]), std::abs(bmax[k])});
    if (periodic_[k]) max_abs = std::max({max_abs, std::abs(dom.lo[k]), std::abs(dom.hi[k])});
  }
  // The radius a query covers is reach cell edges.
  const double edge = cell_size / reach;
  const double margin = 32.0 * DBL_EPSILON * (2.0 * max_abs / edge + 2.0);
  double width = edge * (1.0 + margin);

  // (Capped so that a cell count always fits the int cell coordinates.)
  const double budget = std::min(std::max(kMinCellBudget, kMaxCellsPerParticle * static_cast<double>(n)),
                                 static_cast<double>(std::numeric_limits<int>::max()));
  std::array<double, 3> count{1.0, 1.0, 1.0};
  for (;;) {
    double total = 1.0;
    int spread_axes = 0;
    for (int a = 0; a < dim_; ++a) {
      const auto k = static_cast<std::size_t>(a);
      if (periodic_[k]) {
        count[k] = std::max(1.0, std::floor(dom.period(a) / width));
      } else {
        count[k] = std::floor((bmax[k] - bmin[k]) / width) + 1.0;
      }
      total *= count[k];
      if (count[k] > 1.0) ++spread_axes;
    }
    if (total <= budget) break;
    // Too many cells: grow the edge by the factor that would meet the budget
    // if the box were filled evenly (at least 1 %, so the loop ends).
    const double factor = std::pow(total / budget, 1.0 / std::max(1, spread_axes));
    width *= std::max(1.01, factor);
  }
  cell_size_ = width;

  // The margin is not part of the usable radius; an enlarged edge is.
  max_radius_ = std::max(cell_size, reach * width / (1.0 + margin));
  for (int a = 0; a < 3; ++a) {
    const auto k = static_cast<std::size_t>(a);
    ncell_[k] = static_cast<int>(count[k]);
    if (a >= dim_) {
      origin_[k] = 0.0;
      inv_width_[k] = 0.0;  // every particle in cell 0
      ncell_[k] = 1;
    } else if (periodic_[k]) {
      origin_[k] = dom.lo[k];
      inv_width_[k] = count[k] / dom.period(a);
      max_radius_ = std::min(max_radius_, 0.5 * dom.period(a));
    } else {
      origin_[k] = bmin[k];
      inv_width_[k] = 1.0 / width;
    }
  }
  const std::size_t ncells = static_cast<std::size_t>(ncell_[0]) * static_cast<std::size_t>(ncell_[1]) *
                             static_cast<std::size_t>(ncell_[2]);

  // --- Parallel stable counting sort by linear cell index. Each thread owns
  // a contiguous chunk of particles and a private histogram; an exclusive scan
  // over (cell, thread) gives every thread its write position in each cell,
  // so the scatter needs no atomics and keeps the original order within a
  // cell: the result does not depend on the number of threads.
  cell_of_.resize(n);
  order_.resize(n);
  cell_start_.resize(ncells + 1);  // every entry is written below
  const int max_threads = n > kParallelThreshold ? omp_get_max_threads() : 1;
  histogram_.resize(static_cast<std::size_t>(max_threads) * ncells);
  // Per thread: total count of its block of cells in the scan below.
  // Allocated here because nothing inside the parallel region may throw.
  std::vector<std::uint32_t> chunk_total(static_cast<std::size_t>(max_threads) + 1, 0u);

#pragma omp parallel num_threads(max_threads)
  {
    const int nt = omp_get_num_threads();
    const int t = omp_get_thread_num();
    std::uint32_t* hist = histogram_.data() + static_cast<std::size_t>(t) * ncells;
    std::fill(hist, hist + ncells, 0u);
    const std::size_t b = chunk_begin(n, t, nt), e = chunk_begin(n, t + 1, nt);
    for (std::size_t i = b; i < e; ++i) {
      const auto c = static_cast<std::uint32_t>(cell_index(px[i], py[i], pz[i]));
      cell_of_[i] = c;
      ++hist[c];
    }
#pragma omp barrier
    // all histograms complete

    // Two-level exclusive scan over cells (and threads within a cell): each
    // thread first sums its block of cells, then rewrites the block as write
    // offsets once the block totals have been scanned.
    const std::size_t cb = chunk_begin(ncells, t, nt), ce = chunk_begin(ncells, t + 1, nt);
    std::uint32_t sum = 0;
    for (std::size_t c = cb; c < ce; ++c) {
      for (int u = 0; u < nt; ++u) sum += histogram_[static_cast<std::size_t>(u) * ncells + c];
    }
    chunk_total[static_cast<std::size_t>(t) + 1] = sum;
#pragma omp barrier
#pragma omp single
    for (int u = 0; u < nt; ++u) chunk_total[static_cast<std::size_t>(u) + 1] += chunk_total[static_cast<std::size_t>(u)];
    // implicit barrier
    std::uint32_t running = chunk_total[static_cast<std::size_t>(t)];
    for (std::size_t c = cb; c < ce; ++c) {
      cell_start_[c] = running;
      for (int u = 0; u < nt; ++u) {
        std::uint32_t& h = histogram_[static_cast<std::size_t>(u) * ncells + c];
        const std::uint32_t cnt = h;
        h = running;
        running += cnt;
      }
    }
#pragma omp barrier
    for (std::size_t i = b; i < e; ++i) order_[hist[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }
  cell_start_[ncells] = static_cast<std::uint32_t>(n);

  if (sort_particles) {
    ps.permute(order_);
    sorted_ = true;
  }
}

}  // namespace mpsoil
