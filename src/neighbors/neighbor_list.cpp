#include "neighbors/neighbor_list.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <exception>
#include <stdexcept>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
// The AVX2 and AVX-512 copies of the row scan need GCC's target pragma
// (clang, used for ThreadSanitizer, builds the portable one only).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define MPSOIL_HAVE_WIDE_SCANS 1
#include <immintrin.h>
#else
#define MPSOIL_HAVE_WIDE_SCANS 0
#endif

namespace mpsoil {

namespace {

constexpr std::size_t kParallelThreshold = 4096;

// Slots a segment keeps free past the candidates of the row being scanned:
// the AVX-512 scan stores eight indices at a time, also from its last,
// partial step.
constexpr std::size_t kScanSlack = 8;

// Where a scan writes: the full row at full[w], and with Near also the
// entries within the near radius at near[wn]. The caller made room for
// every candidate in both.
struct RowOut {
  std::uint32_t* full;
  std::size_t w;
  std::uint32_t* near;
  std::size_t wn;
};

// The rows [b, e) that thread t of the nt in the current parallel region
// builds: its range of `split`, which the table's segments then follow.
struct ThreadRows {
  std::size_t b, e;
  int t, nt;
};
ThreadRows thread_rows(std::size_t n, const WorkSplit& split) {
  const int nt = omp_get_num_threads();
  const int t = omp_get_thread_num();
  return {split.begin(n, t, nt), split.begin(n, t + 1, nt), t, nt};
}

void check_near_radius(double near_radius, double radius) {
  if (!(near_radius > 0.0 && near_radius <= radius))
    throw std::invalid_argument(fmt::format(
        "NeighborList: near radius {} is not in (0, {}], the list's radius", near_radius, radius));
}

// Threads of a table-building pass over n rows.
int row_threads(std::size_t n) { return n > kParallelThreshold ? omp_get_max_threads() : 1; }

// Runs work(b, e, t) on the rows of each thread of a region of nt_max, then
// finish(b, e, t, nt, ok) on every thread (it may hold barriers: every
// thread reaches it, whether or not its work threw). An exception must not
// leave a parallel region (that terminates the program): the first one is
// returned, for the caller to rethrow after the region, with the team size
// the runtime gave (it may be smaller than asked for).
// The rows go by `split`, which learns from the time each thread's work took.
template <class Work, class Finish>
std::pair<int, std::exception_ptr> run_row_chunks(std::size_t n, int nt_max, WorkSplit& split, Work&& work,
                                                  Finish&& finish) {
  int nt_used = nt_max;
  std::exception_ptr error;
  ThreadTimes times;
#pragma omp parallel num_threads(nt_max)
  {
    // Not a structured binding: clang 14 cannot refer to one inside the
    // `single` below (an OpenMP construct is a nested context to it).
    const ThreadRows rows = thread_rows(n, split);
    const std::size_t b = rows.b, e = rows.e;
    const int t = rows.t, nt = rows.nt;
#pragma omp single
    nt_used = nt;
    // implicit barrier
    bool ok = true;
    const auto t0 = ThreadTimes::Clock::now();
    try {
      work(b, e, t);
    } catch (...) {
#pragma omp critical(mpsoil_neighbor_list_error)
      if (!error) error = std::current_exception();
      ok = false;
    }
    times.add(t, t0);
    finish(b, e, t, nt, ok);
  }
  if (!error) times.teach(split, n, nt_used);
  return {nt_used, error};
}

// Positions in slot order, for scanning an unsorted grid like a sorted one:
// built by NeighborList::build (slot_of is the inverse of the grid's order).
struct SlotCopy {
  const double* x = nullptr;
  const double* y = nullptr;
  const double* z = nullptr;
  const std::uint32_t* slot_of = nullptr;
};

// Grows a segment so that it can take `need` entries. The new size is
// projected from the rows written so far (rows are about equally long in a
// fluid), so a segment is sized close to its final length on the first build
// instead of ending up to 50 % oversized by plain doubling; the 1/8 minimum
// step bounds the number of copies when the projection is too low (the first
// rows of a chunk may lie on a free surface). Later builds of a similar set
// reuse the block and never reallocate.
void grow_block(std::unique_ptr<std::uint32_t[]>& data, std::size_t& capacity, std::size_t used,
                std::size_t need, std::size_t rows_done, std::size_t rows_total) {
  std::size_t cap = std::max(need, capacity + capacity / 8 + 1024);
  if (rows_done > 0) {
    const double per_row = static_cast<double>(used) / static_cast<double>(rows_done);
    const auto projected =
        static_cast<std::size_t>(1.02 * per_row * static_cast<double>(rows_total)) + need - used;
    cap = std::max(cap, projected);
  }
  std::unique_ptr<std::uint32_t[]> fresh(new std::uint32_t[cap]);
  std::copy(data.get(), data.get() + used, fresh.get());
  data = std::move(fresh);
  capacity = cap;
}

// One thread's rows [b, e): the full segment and, with Near, the near one.
struct ChunkOut {
  std::uint64_t* offsets;
  std::uint64_t* near_offsets;
  std::unique_ptr<std::uint32_t[]>* data;
  std::size_t* capacity;
  std::size_t used = 0;
  std::unique_ptr<std::uint32_t[]>* near_data;
  std::size_t* near_capacity;
  std::size_t near_used = 0;
};

// The row scan, compiled three times (row_scan.inc): portable, two
// candidates a step with SSE2; for AVX2, four a step with one compressed
// store of the accepted indices (a faster neighbour phase: bench
// BM_NeighborListScan in bench/bench_kernels.cpp); for AVX-512, eight a step with mask
// registers and the compress instruction. build() takes the widest the CPU
// has (capped by limit_scan_kernel); the lists are the same bit for bit.
namespace portable {
#define MPSOIL_ROW_SCAN_LANES 2
#include "neighbors/row_scan.inc"
#undef MPSOIL_ROW_SCAN_LANES
}  // namespace portable

#if MPSOIL_HAVE_WIDE_SCANS
#pragma GCC push_options
#pragma GCC target("avx2,popcnt")
namespace avx2 {

// pshufb control that packs the 32-bit lanes set in a 4-bit mask to the
// front, in lane order (the other bytes zero).
inline __m128i compress_lanes(unsigned mask) {
  alignas(16) static const std::array<std::array<std::uint8_t, 16>, 16> table = [] {
    std::array<std::array<std::uint8_t, 16>, 16> t{};
    for (unsigned m = 0; m < 16; ++m) {
      unsigned out = 0;
      for (unsigned lane = 0; lane < 4; ++lane) {
        if (!(m & (1u << lane))) continue;
        for (unsigned byte = 0; byte < 4; ++byte)
          t[m][4 * out + byte] = static_cast<std::uint8_t>(4 * lane + byte);
        ++out;
      }
      for (unsigned k = 4 * out; k < 16; ++k) t[m][k] = 0x80;
    }
    return t;
  }();
  return _mm_load_si128(reinterpret_cast<const __m128i*>(table[mask].data()));
}

#define MPSOIL_ROW_SCAN_LANES 4
#include "neighbors/row_scan.inc"
#undef MPSOIL_ROW_SCAN_LANES
}  // namespace avx2
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("avx512f,avx512vl,popcnt")
// GCC's AVX-512F target brings FMA with it; the project's -ffp-contract=off
// (CMakeLists.txt) keeps every product and sum here apart, as in the
// portable scan.
namespace avx512 {
#define MPSOIL_ROW_SCAN_LANES 8
#include "neighbors/row_scan.inc"
#undef MPSOIL_ROW_SCAN_LANES
}  // namespace avx512
#pragma GCC pop_options
#endif

// The widest scan this CPU (and this build) runs.
NeighborList::ScanKernel widest_scan_kernel() {
#if MPSOIL_HAVE_WIDE_SCANS
  static const NeighborList::ScanKernel widest = [] {
    if (!__builtin_cpu_supports("popcnt")) return NeighborList::ScanKernel::sse2;
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl"))
      return NeighborList::ScanKernel::avx512;
    if (__builtin_cpu_supports("avx2")) return NeighborList::ScanKernel::avx2;
    return NeighborList::ScanKernel::sse2;
  }();
  return widest;
#else
  return NeighborList::ScanKernel::sse2;
#endif
}

std::atomic<NeighborList::ScanKernel> scan_kernel_cap{NeighborList::ScanKernel::avx512};

// One thread's chunk of a build, with the scan `kernel`.
template <bool Near>
void scan_chunk_on(NeighborList::ScanKernel kernel, const ParticleSet& ps, const CellGrid& grid, double r2max,
                   double r2near, std::size_t b, std::size_t e, const SlotCopy& copy, ChunkOut& c) {
#if MPSOIL_HAVE_WIDE_SCANS
  if (kernel == NeighborList::ScanKernel::avx512) {
    avx512::scan_chunk<Near>(ps, grid, r2max, r2near, b, e, copy, c);
    return;
  }
  if (kernel == NeighborList::ScanKernel::avx2) {
    avx2::scan_chunk<Near>(ps, grid, r2max, r2near, b, e, copy, c);
    return;
  }
#endif
  (void)kernel;
  portable::scan_chunk<Near>(ps, grid, r2max, r2near, b, e, copy, c);
}

}  // namespace

bool NeighborList::has_scan_kernel(ScanKernel kernel) { return kernel <= widest_scan_kernel(); }

NeighborList::ScanKernel NeighborList::scan_kernel() {
  return std::min(widest_scan_kernel(), scan_kernel_cap.load(std::memory_order_relaxed));
}

NeighborList::ScanKernel NeighborList::limit_scan_kernel(ScanKernel widest) {
  return scan_kernel_cap.exchange(widest);
}

const char* NeighborList::scan_kernel_name(ScanKernel kernel) {
  switch (kernel) {
    case ScanKernel::sse2:
      return "sse2";
    case ScanKernel::avx2:
      return "avx2";
    case ScanKernel::avx512:
      return "avx512";
  }
  return "unknown";
}

std::size_t NeighborList::Table::memory_bytes() const {
  std::size_t bytes = offsets.capacity() * sizeof(std::uint64_t) + segments.capacity() * sizeof(Segment);
  for (const Segment& s : segments) bytes += s.capacity * sizeof(std::uint32_t);
  return bytes;
}

std::size_t NeighborList::memory_bytes() const {
  return full_.memory_bytes() + near_.memory_bytes() +
         (slot_x_.capacity() + slot_y_.capacity() + slot_z_.capacity()) * sizeof(double) +
         slot_of_.capacity() * sizeof(std::uint32_t);
}

void NeighborList::Table::clear_rows(std::size_t b, std::size_t e, int t) {
  std::fill(offsets.begin() + static_cast<std::ptrdiff_t>(b) + 1,
            offsets.begin() + static_cast<std::ptrdiff_t>(e) + 1, std::uint64_t{0});
  segments[static_cast<std::size_t>(t)].base = 0;
}

void NeighborList::Table::finish_offsets(std::size_t b, std::size_t e, int t, int nt) {
#pragma omp barrier
#pragma omp single
  {
    std::uint64_t base = 0;
    for (int u = 0; u < nt; ++u) {
      Segment& s = segments[static_cast<std::size_t>(u)];
      const std::uint64_t count = s.base;
      s.base = base;
      base += count;
    }
  }
  // implicit barrier: turn row lengths into global offsets, per segment.
  std::uint64_t running = segments[static_cast<std::size_t>(t)].base;
  for (std::size_t i = b; i < e; ++i) {
    running += offsets[i + 1];
    offsets[i + 1] = running;
  }
}

void NeighborList::build(const ParticleSet& ps, const CellGrid& grid, double radius, double near_radius) {
  const std::size_t n = ps.size();
  if (grid.size() != n || grid.dimension() != ps.dimension()) {
    throw std::invalid_argument(fmt::format(
        "NeighborList: the grid was built for {} particles in {}-D, the set has {} in {}-D; rebuild the grid",
        grid.size(), grid.dimension(), n, ps.dimension()));
  }
  grid.check_radius(radius);
  if (near_radius != 0.0) check_near_radius(near_radius, radius);
  const bool near = near_radius > 0.0;
  dim_ = ps.dimension();
  radius_ = radius;
  near_radius_ = 0.0;
  image_ = grid.image();
  full_.offsets.resize(n + 1);
  full_.offsets[0] = 0;
  if (near) {
    near_.offsets.resize(n + 1);
    near_.offsets[0] = 0;
  }
  const double r2max = radius * radius;
  const double r2near = near_radius * near_radius;
  SlotCopy copy;
  if (!grid.sorted() && !image_.any) {
    // Positions in slot order (see scan_rows): one gather pass here instead
    // of an indirect load per candidate in the scan.
    slot_x_.resize(n);
    slot_y_.resize(n);
    slot_z_.resize(n);
    slot_of_.resize(n);
    const std::uint32_t* order = grid.order().data();
    const auto nn = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
    for (std::int64_t k = 0; k < nn; ++k) {
      const std::uint32_t j = order[k];
      slot_x_[static_cast<std::size_t>(k)] = ps.x[j];
      slot_y_[static_cast<std::size_t>(k)] = ps.y[j];
      slot_z_[static_cast<std::size_t>(k)] = ps.z[j];
      slot_of_[j] = static_cast<std::uint32_t>(k);
    }
    copy = {slot_x_.data(), slot_y_.data(), slot_z_.data(), slot_of_.data()};
  }

  const ScanKernel kernel = scan_kernel();
  const int nt_max = row_threads(n);
  full_.segments.resize(static_cast<std::size_t>(nt_max));
  if (near) near_.segments.resize(static_cast<std::size_t>(nt_max));
  const auto [nt_used, error] = run_row_chunks(
      n, nt_max, build_split_[grid.sorted() ? 0 : 1],
      [&](std::size_t b, std::size_t e, int t) {
        Segment& seg = full_.segments[static_cast<std::size_t>(t)];
        seg.first = b;
        Segment* nseg = near ? &near_.segments[static_cast<std::size_t>(t)] : nullptr;
        if (nseg) nseg->first = b;
        ChunkOut out{
            full_.offsets.data(),         near ? near_.offsets.data() : nullptr, &seg.data, &seg.capacity, 0,
            nseg ? &nseg->data : nullptr, nseg ? &nseg->capacity : nullptr,      0};
        if (near) {
          scan_chunk_on<true>(kernel, ps, grid, r2max, r2near, b, e, copy, out);
        } else {
          scan_chunk_on<false>(kernel, ps, grid, r2max, r2near, b, e, copy, out);
        }
        // seg.base holds the segment's entry count until finish_offsets
        // turns the counts into global offsets.
        seg.base = out.used;
        if (nseg) nseg->base = out.near_used;
      },
      [&](std::size_t b, std::size_t e, int t, int nt, bool ok) {
        if (!ok) {
          full_.clear_rows(b, e, t);
          if (near) near_.clear_rows(b, e, t);
        }
        full_.finish_offsets(b, e, t, nt);
        if (near) near_.finish_offsets(b, e, t, nt);
      });
  // The runtime may have given fewer threads than asked for; segment_of
  // assumes exactly one segment per chunk.
  full_.segments.resize(static_cast<std::size_t>(nt_used));
  if (near) near_.segments.resize(static_cast<std::size_t>(nt_used));
  if (error) {
    // Leave a valid, empty list rather than a half-built one.
    full_.offsets.assign(1, 0);
    full_.segments.clear();
    radius_ = 0.0;
    std::rethrow_exception(error);
  }
  near_radius_ = near_radius;
  near_filtered_ = near_radius;
}

void NeighborList::refilter_near(const ParticleSet& ps, double near_radius,
                                 std::span<const std::uint8_t> rows) {
  const std::size_t n = size();
  if (ps.size() != n || ps.dimension() != dim_) {
    throw std::invalid_argument(fmt::format(
        "NeighborList: the list holds {} particles in {}-D, the set has {} in {}-D; rebuild the list", n,
        dim_, ps.size(), ps.dimension()));
  }
  check_near_radius(near_radius, radius_);
  if (!rows.empty() && rows.size() != n)
    throw std::invalid_argument(
        fmt::format("NeighborList: refilter_near got {} row flags for {} particles", rows.size(), n));
  const std::uint8_t* wanted = rows.empty() ? nullptr : rows.data();
  near_radius_ = 0.0;
  near_.offsets.resize(n + 1);
  near_.offsets[0] = 0;
  const double r2near = near_radius * near_radius;
  const double* px = ps.x.data();
  const double* py = ps.y.data();
  const double* pz = ps.z.data();
  const int nt_max = row_threads(n);
  near_.segments.resize(static_cast<std::size_t>(nt_max));
  const auto [nt_used, error] = run_row_chunks(
      n, nt_max, refilter_split_,
      [&](std::size_t b, std::size_t e, int t) {
        Segment& seg = near_.segments[static_cast<std::size_t>(t)];
        seg.first = b;
        // The full rows bound the near ones: one allocation at most.
        const std::size_t need = static_cast<std::size_t>(full_.offsets[e] - full_.offsets[b]);
        if (need > seg.capacity) grow_block(seg.data, seg.capacity, 0, need, 0, e - b);
        std::uint32_t* out = seg.data.get();
        const auto filter = [&](auto periodic, auto planar) {
          std::size_t used = 0;
          for (std::size_t i = b; i < e; ++i) {
            if (wanted && !wanted[i]) {
              near_.offsets[i + 1] = 0;
              continue;
            }
            const double xi = px[i], yi = py[i], zi = pz[i];
            std::size_t w = used;
            for (const std::uint32_t j : full_.row(i)) {
              double dx = px[j] - xi;
              double dy = py[j] - yi;
              double dz = planar ? 0.0 : pz[j] - zi;
              if constexpr (periodic) image_.apply(dx, dy, dz);
              // In 2-D every z is 0: leaving out the +0 term changes no bit.
              const double r2 = planar ? dx * dx + dy * dy : dx * dx + dy * dy + dz * dz;
              out[w] = j;
              w += static_cast<std::size_t>(r2 < r2near);
            }
            near_.offsets[i + 1] = w - used;
            used = w;
          }
          return used;
        };
        const bool planar = dim_ == 2 && !image_.any;
        const std::size_t used = image_.any ? filter(std::true_type{}, std::false_type{})
                                 : planar   ? filter(std::false_type{}, std::true_type{})
                                            : filter(std::false_type{}, std::false_type{});
        seg.base = used;
      },
      [&](std::size_t b, std::size_t e, int t, int nt, bool ok) {
        if (!ok) near_.clear_rows(b, e, t);
        near_.finish_offsets(b, e, t, nt);
      });
  near_.segments.resize(static_cast<std::size_t>(nt_used));
  if (error) std::rethrow_exception(error);
  near_radius_ = near_radius;
  near_filtered_ = near_radius;
}

}  // namespace mpsoil
