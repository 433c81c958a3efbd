#include "mps/pair_geometry.hpp"

#include <atomic>
#include <cmath>
#include <cstdint>

#if defined(__x86_64__) && defined(__GNUC__)
#define MPSOIL_HAVE_AVX2_PAIRS 1
#include <immintrin.h>
#else
#define MPSOIL_HAVE_AVX2_PAIRS 0
#endif

namespace mpsoil {

namespace {

// One pair at a time (pair_offset): puts pair (i, j) in slot `at` of b, all
// but w; returns r^2.
inline double scalar_pair(const PairOrigin& o, std::uint32_t j, int at, PairBlock& b) {
  b.j[at] = j;
  return b.r2[at] = pair_offset(o, j, b.dx[at], b.dy[at], b.dz[at]);
}

inline double scalar_weight(const PairOrigin& o, double r2) { return o.radius / std::sqrt(r2) - 1.0; }

void portable_dense(const PairOrigin& o, const std::uint32_t* js, int m, PairBlock& b) {
  for (int k = 0; k < m; ++k) b.w[k] = scalar_weight(o, scalar_pair(o, js[k], k, b));
}

// The same, keeping only the pairs inside the radius (a pair outside is
// overwritten by the next), with a weight for those only.
int portable_packed(const PairOrigin& o, const std::uint32_t* js, int m, PairBlock& b) {
  const double r2max = o.radius * o.radius;
  int kept = 0;
  for (int k = 0; k < m; ++k) {
    const double r2 = scalar_pair(o, js[k], kept, b);
    if (!(r2 < r2max && r2 > 0.0)) continue;
    b.w[kept] = scalar_weight(o, r2);
    ++kept;
  }
  return kept;
}

#if MPSOIL_HAVE_AVX2_PAIRS
// For a 4-bit mask of kept lanes, the vpermd controls that move those lanes
// to the front in lane order: `doubles` for a vector of four doubles (two
// 32-bit halves a lane), `indices` for four 32-bit indices.
struct PackControls {
  alignas(32) std::int32_t doubles[16][8];
  alignas(32) std::int32_t indices[16][8];
};

constexpr PackControls make_pack_controls() {
  PackControls c{};
  for (int mask = 0; mask < 16; ++mask) {
    int out = 0;
    for (int lane = 0; lane < 4; ++lane) {
      if (!(mask & (1 << lane))) continue;
      c.doubles[mask][2 * out] = 2 * lane;
      c.doubles[mask][2 * out + 1] = 2 * lane + 1;
      c.indices[mask][out] = lane;
      ++out;
    }
  }
  return c;
}
constexpr PackControls kPack = make_pack_controls();

// minimum_image() four lanes at a time: d - period * nearbyint(d / period),
// rounded in the current mode as nearbyint is.
__attribute__((target("avx2"))) inline __m256d minimum_image4(__m256d d, double period) {
  const __m256d p = _mm256_set1_pd(period);
  return _mm256_sub_pd(d, _mm256_mul_pd(p, _mm256_round_pd(_mm256_div_pd(d, p), _MM_FROUND_CUR_DIRECTION)));
}

__attribute__((target("avx2"))) inline void store_packed(double* at, __m256d v, __m256i control) {
  _mm256_storeu_pd(at, _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(v), control)));
}

// Four neighbours from js[k]: x_ij, r^2 and the indices. Lanes past m
// repeat the last neighbour (so no load leaves the row); `valid` says how
// many are real.
struct Group4 {
  __m256d dx, dy, dz, r2;
  std::uint32_t j[4];
  int valid;
};

__attribute__((target("avx2"))) inline Group4 load_group(const PairOrigin& o, const std::uint32_t* js, int k,
                                                         int m) {
  Group4 g;
  g.valid = m - k < 4 ? m - k : 4;
  g.j[0] = js[k];
  for (int l = 1; l < 4; ++l) g.j[l] = l < g.valid ? js[k + l] : g.j[l - 1];
  const std::uint32_t* j = g.j;
  g.dx = _mm256_sub_pd(_mm256_set_pd(o.px[j[3]], o.px[j[2]], o.px[j[1]], o.px[j[0]]), _mm256_set1_pd(o.xi));
  g.dy = _mm256_sub_pd(_mm256_set_pd(o.py[j[3]], o.py[j[2]], o.py[j[1]], o.py[j[0]]), _mm256_set1_pd(o.yi));
  // In 2-D every z is 0 (ParticleSet), and so is every dz: no loads.
  g.dz = o.planar ? _mm256_setzero_pd()
                  : _mm256_sub_pd(_mm256_set_pd(o.pz[j[3]], o.pz[j[2]], o.pz[j[1]], o.pz[j[0]]),
                                  _mm256_set1_pd(o.zi));
  if (o.image != nullptr) {
    const MinimumImage& im = *o.image;
    if (im.periodic[0]) g.dx = minimum_image4(g.dx, im.period[0]);
    if (im.periodic[1]) g.dy = minimum_image4(g.dy, im.period[1]);
    if (im.periodic[2]) g.dz = minimum_image4(g.dz, im.period[2]);
  }
  // (dx dx + dy dy) + dz dz, the scalar expression's order.
  g.r2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(g.dx, g.dx), _mm256_mul_pd(g.dy, g.dy)),
                       _mm256_mul_pd(g.dz, g.dz));
  return g;
}

__attribute__((target("avx2"))) inline __m256d weight4(__m256d r2, double radius) {
  return _mm256_sub_pd(_mm256_div_pd(_mm256_set1_pd(radius), _mm256_sqrt_pd(r2)), _mm256_set1_pd(1.0));
}

// Every lane, four pairs a step. Loads stay scalar: gathers are slower than
// scalar loads on the CPUs measured (docs/PERFORMANCE.md, the row sums).
__attribute__((target("avx2"))) void avx2_dense(const PairOrigin& o, const std::uint32_t* js, int m,
                                                PairBlock& b) {
  for (int k = 0; k < m; k += 4) {
    const Group4 g = load_group(o, js, k, m);
    _mm256_store_pd(b.dx + k, g.dx);
    _mm256_store_pd(b.dy + k, g.dy);
    _mm256_store_pd(b.dz + k, g.dz);
    _mm256_store_pd(b.r2 + k, g.r2);
    _mm256_store_pd(b.w + k, weight4(g.r2, o.radius));
  }
}

// Two passes: the groups of four with the lanes inside the radius packed to
// the front of b, then the weights of the kept pairs, four at a time.
__attribute__((target("avx2"))) int avx2_packed(const PairOrigin& o, const std::uint32_t* js, int m,
                                                PairBlock& b) {
  const __m256d r2max = _mm256_set1_pd(o.radius * o.radius), zero = _mm256_setzero_pd();
  int kept = 0;
  for (int k = 0; k < m; k += 4) {
    const Group4 g = load_group(o, js, k, m);
    const __m256d inside =
        _mm256_and_pd(_mm256_cmp_pd(g.r2, r2max, _CMP_LT_OQ), _mm256_cmp_pd(g.r2, zero, _CMP_GT_OQ));
    const int mask = _mm256_movemask_pd(inside) & ((1 << g.valid) - 1);
    const __m256i control = _mm256_load_si256(reinterpret_cast<const __m256i*>(kPack.doubles[mask]));
    store_packed(b.dx + kept, g.dx, control);
    store_packed(b.dy + kept, g.dy, control);
    store_packed(b.dz + kept, g.dz, control);
    store_packed(b.r2 + kept, g.r2, control);
    const __m256i ids = _mm256_castsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(g.j)));
    const __m256i packed_ids = _mm256_permutevar8x32_epi32(
        ids, _mm256_load_si256(reinterpret_cast<const __m256i*>(kPack.indices[mask])));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(b.j + kept), _mm256_castsi256_si128(packed_ids));
    kept += __builtin_popcount(static_cast<unsigned>(mask));
  }
  // The last group of four may reach past `kept`: give it a harmless r^2.
  _mm256_storeu_pd(b.r2 + kept, _mm256_set1_pd(1.0));
  for (int k = 0; k < kept; k += 4) _mm256_store_pd(b.w + k, weight4(_mm256_load_pd(b.r2 + k), o.radius));
  return kept;
}

PairKernelKind widest_on_cpu() {
  __builtin_cpu_init();  // may run before main (the static below)
  if (__builtin_cpu_supports("avx2")) return PairKernelKind::avx2;
  return PairKernelKind::portable;
}
constexpr PairKernels kAvx2{avx2_dense, avx2_packed};
#else
PairKernelKind widest_on_cpu() { return PairKernelKind::portable; }
#endif
constexpr PairKernels kPortable{portable_dense, portable_packed};

const PairKernels* kernels_of(PairKernelKind kind) {
  switch (kind) {
    case PairKernelKind::avx2:
#if MPSOIL_HAVE_AVX2_PAIRS
      return &kAvx2;
#else
      return nullptr;
#endif
    case PairKernelKind::portable:
      return &kPortable;
  }
  return &kPortable;
}

const PairKernelKind kWidestOnCpu = widest_on_cpu();
std::atomic<PairKernelKind> g_kind{kWidestOnCpu};
std::atomic<const PairKernels*> g_kernels{kernels_of(kWidestOnCpu)};

}  // namespace

const PairKernels& pair_kernels() { return *g_kernels.load(std::memory_order_relaxed); }

PairKernelKind pair_kernel_kind() { return g_kind.load(std::memory_order_relaxed); }

const char* pair_kernel_name(PairKernelKind kind) {
  switch (kind) {
    case PairKernelKind::avx2:
      return "avx2";
    case PairKernelKind::portable:
      return "portable";
  }
  return "portable";
}

const PairKernels* pair_kernels_of(PairKernelKind kind) {
  return static_cast<int>(kind) <= static_cast<int>(kWidestOnCpu) ? kernels_of(kind) : nullptr;
}

PairKernelKind limit_pair_kernels(PairKernelKind widest) {
  const PairKernelKind use =
      static_cast<int>(widest) < static_cast<int>(kWidestOnCpu) ? widest : kWidestOnCpu;
  g_kernels.store(kernels_of(use), std::memory_order_relaxed);
  return g_kind.exchange(use, std::memory_order_relaxed);
}

}  // namespace mpsoil
