#include "neighbors/neighbor_list.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <exception>
#include <stdexcept>

#include <fmt/format.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace mpsoil {

namespace {

constexpr std::size_t kParallelThreshold = 4096;

// Appends the slots k in [b, e) with r2 < r2max to out[w...] (sorted grid,
// no periodic axis: slot = particle index, positions contiguous). The accept
// test is branchless: the index is always stored and the write position only
// advances for a neighbour, because about one candidate in eight is
// accepted and a branch on that would mispredict constantly. Two candidates
// per step with SSE2 (part of every x86-64): packed IEEE operations in the
// same order give bit-identical r2 to the scalar expression, so the cut-off
// decision is the same as in CellGrid::for_each_neighbor.
inline std::size_t scan_contiguous(const double* px, const double* py, const double* pz, double xi, double yi,
                                   double zi, double r2max, std::uint32_t b, std::uint32_t e, std::uint32_t* out,
                                   std::size_t w) {
  std::uint32_t k = b;
#if defined(__SSE2__)
  const __m128d vx = _mm_set1_pd(xi), vy = _mm_set1_pd(yi), vz = _mm_set1_pd(zi), vr2 = _mm_set1_pd(r2max);
  for (; k + 2 <= e; k += 2) {
    const __m128d dx = _mm_sub_pd(_mm_loadu_pd(px + k), vx);
    const __m128d dy = _mm_sub_pd(_mm_loadu_pd(py + k), vy);
    const __m128d dz = _mm_sub_pd(_mm_loadu_pd(pz + k), vz);
    const __m128d r2 = _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), _mm_mul_pd(dz, dz));
    const auto m = static_cast<unsigned>(_mm_movemask_pd(_mm_cmplt_pd(r2, vr2)));
    out[w] = k;
    w += m & 1u;
    out[w] = k + 1;
    w += m >> 1;
  }
#endif
  for (; k < e; ++k) {
    const double dx = px[k] - xi, dy = py[k] - yi, dz = pz[k] - zi;
    const double r2 = dx * dx + dy * dy + dz * dz;
    out[w] = k;
    w += static_cast<std::size_t>(r2 < r2max);
  }
  return w;
}

// Scans the candidate slots of particle i and appends its neighbours to
// `out` at `used` (the caller made room for every candidate).
template <bool Sorted, bool Periodic>
void scan_rows(const ParticleSet& ps, const CellGrid& grid, double r2max, std::size_t i, const NeighborRanges& nr,
               std::uint32_t* out, std::size_t& used) {
  const double* px = ps.x.data();
  const double* py = ps.y.data();
  const double* pz = ps.z.data();
  const double xi = px[i], yi = py[i], zi = pz[i];
  const auto self = static_cast<std::uint32_t>(i);
  std::size_t w = used;
  if constexpr (Sorted && !Periodic) {
    // The fast path. Particle i sits in one of the ranges (its own cell);
    // splitting that range around it removes the self test from the loop.
    for (int r = 0; r < nr.count; ++r) {
      const SlotRange s = nr.range[static_cast<std::size_t>(r)];
      if (s.begin <= self && self < s.end) {
        w = scan_contiguous(px, py, pz, xi, yi, zi, r2max, s.begin, self, out, w);
        w = scan_contiguous(px, py, pz, xi, yi, zi, r2max, self + 1, s.end, out, w);
      } else {
        w = scan_contiguous(px, py, pz, xi, yi, zi, r2max, s.begin, s.end, out, w);
      }
    }
  } else {
    const std::uint32_t* order = grid.order().data();
    const MinimumImage& image = grid.image();
    for (int r = 0; r < nr.count; ++r) {
      const SlotRange s = nr.range[static_cast<std::size_t>(r)];
      for (std::uint32_t k = s.begin; k < s.end; ++k) {
        const std::uint32_t j = Sorted ? k : order[k];
        double dx = px[j] - xi;
        double dy = py[j] - yi;
        double dz = pz[j] - zi;
        if constexpr (Periodic) image.apply(dx, dy, dz);
        // Same expression, same order as CellGrid::for_each_neighbor.
        const double r2 = dx * dx + dy * dy + dz * dz;
        out[w] = j;
        w += static_cast<std::size_t>((r2 < r2max) & (j != self));
      }
    }
  }
  used = w;
}

// Grows a segment so that it can take `need` entries. The new size is
// projected from the rows written so far (rows are about equally long in a
// fluid), so a segment is sized close to its final length on the first build
// instead of ending up to 50 % oversized by plain doubling; the 1/8 minimum
// step bounds the number of copies when the projection is too low (the first
// rows of a chunk may lie on a free surface). Later builds of a similar set
// reuse the block and never reallocate.
void grow_block(std::unique_ptr<std::uint32_t[]>& data, std::size_t& capacity, std::size_t used, std::size_t need,
                std::size_t rows_done, std::size_t rows_total) {
  std::size_t cap = std::max(need, capacity + capacity / 8 + 1024);
  if (rows_done > 0) {
    const double per_row = static_cast<double>(used) / static_cast<double>(rows_done);
    const auto projected = static_cast<std::size_t>(1.02 * per_row * static_cast<double>(rows_total)) + need - used;
    cap = std::max(cap, projected);
  }
  std::unique_ptr<std::uint32_t[]> fresh(new std::uint32_t[cap]);
  std::copy(data.get(), data.get() + used, fresh.get());
  data = std::move(fresh);
  capacity = cap;
}

template <bool Sorted, bool Periodic>
void scan_chunk(const ParticleSet& ps, const CellGrid& grid, double r2max, std::size_t b, std::size_t e,
                std::uint64_t* offsets, std::unique_ptr<std::uint32_t[]>& data, std::size_t& capacity,
                std::size_t& used) {
  const double* px = ps.x.data();
  const double* py = ps.y.data();
  const double* pz = ps.z.data();
  // Consecutive particles of a sorted set share a cell (about 9 per cell at
  // R = 2.1 l0 in 3-D), and with it the candidate ranges.
  std::array<int, 3> cell{-1, -1, -1};
  NeighborRanges nr;
  std::size_t candidates = 0;
  for (std::size_t i = b; i < e; ++i) {
    const std::array<int, 3> c = grid.cell_coords(px[i], py[i], pz[i]);
    if (c != cell) {
      cell = c;
      nr = grid.neighbor_ranges(c);
      candidates = 0;
      for (int r = 0; r < nr.count; ++r) {
        candidates += nr.range[static_cast<std::size_t>(r)].end - nr.range[static_cast<std::size_t>(r)].begin;
      }
    }
    if (used + candidates > capacity) grow_block(data, capacity, used, used + candidates, i - b, e - b);
    const std::size_t before = used;
    scan_rows<Sorted, Periodic>(ps, grid, r2max, i, nr, data.get(), used);
    offsets[i + 1] = used - before;  // row length for now; made global below
  }
}

}  // namespace

std::size_t NeighborList::memory_bytes() const {
  std::size_t bytes = offsets_.capacity() * sizeof(std::uint64_t) + segments_.capacity() * sizeof(Segment);
  for (const Segment& s : segments_) bytes += s.capacity * sizeof(std::uint32_t);
  return bytes;
}

void NeighborList::build(const ParticleSet& ps, const CellGrid& grid, double radius) {
  const std::size_t n = ps.size();
  if (grid.size() != n || grid.dimension() != ps.dimension()) {
    throw std::invalid_argument(fmt::format(
        "NeighborList: the grid was built for {} particles in {}-D, the set has {} in {}-D; rebuild the grid",
        grid.size(), grid.dimension(), n, ps.dimension()));
  }
  grid.check_radius(radius);
  dim_ = ps.dimension();
  radius_ = radius;
  image_ = grid.image();
  offsets_.resize(n + 1);
  offsets_[0] = 0;
  const double r2max = radius * radius;

  const int nt_max = n > kParallelThreshold ? omp_get_max_threads() : 1;
  segments_.resize(static_cast<std::size_t>(nt_max));
  int nt_used = nt_max;
  std::exception_ptr error;
#pragma omp parallel num_threads(nt_max)
  {
    const int nt = omp_get_num_threads();
    const int t = omp_get_thread_num();
#pragma omp single
    nt_used = nt;
    // implicit barrier
    const std::size_t b = n * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt);
    const std::size_t e = n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(nt);
    Segment& seg = segments_[static_cast<std::size_t>(t)];
    seg.first = b;
    std::size_t used = 0;
    const bool periodic = grid.image().any;
    // An exception must not leave a parallel region (that terminates the
    // program): an allocation failure is carried out and rethrown below,
    // after every thread has passed the barriers.
    try {
      if (grid.sorted()) {
        if (periodic) {
          scan_chunk<true, true>(ps, grid, r2max, b, e, offsets_.data(), seg.data, seg.capacity, used);
        } else {
          scan_chunk<true, false>(ps, grid, r2max, b, e, offsets_.data(), seg.data, seg.capacity, used);
        }
      } else if (periodic) {
        scan_chunk<false, true>(ps, grid, r2max, b, e, offsets_.data(), seg.data, seg.capacity, used);
      } else {
        scan_chunk<false, false>(ps, grid, r2max, b, e, offsets_.data(), seg.data, seg.capacity, used);
      }
    } catch (...) {
#pragma omp critical(mpsoil_neighbor_list_error)
      if (!error) error = std::current_exception();
      used = 0;
      std::fill(offsets_.begin() + static_cast<std::ptrdiff_t>(b) + 1,
                offsets_.begin() + static_cast<std::ptrdiff_t>(e) + 1, std::uint64_t{0});
    }
    // seg.base holds the segment's entry count until the scan below turns
    // the counts into global offsets.
    seg.base = used;
#pragma omp barrier
#pragma omp single
    {
      std::uint64_t base = 0;
      for (int u = 0; u < nt; ++u) {
        Segment& s = segments_[static_cast<std::size_t>(u)];
        const std::uint64_t count = s.base;
        s.base = base;
        base += count;
      }
    }
    // implicit barrier: turn row lengths into global offsets, per segment.
    std::uint64_t running = seg.base;
    for (std::size_t i = b; i < e; ++i) {
      running += offsets_[i + 1];
      offsets_[i + 1] = running;
    }
  }
  // The runtime may have given fewer threads than asked for; segment_of
  // assumes exactly one segment per chunk.
  segments_.resize(static_cast<std::size_t>(nt_used));
  if (error) {
    // Leave a valid, empty list rather than a half-built one.
    offsets_.assign(1, 0);
    segments_.clear();
    radius_ = 0.0;
    std::rethrow_exception(error);
  }
}

}  // namespace mpsoil
