#include "mps/pair_geometry.hpp"

#include <atomic>
#include <cmath>

#if defined(__x86_64__) && defined(__GNUC__)
#define MPSOIL_HAVE_AVX2_PAIRS 1
#include <immintrin.h>
#else
#define MPSOIL_HAVE_AVX2_PAIRS 0
#endif

namespace mpsoil {

namespace {

// The expressions of the scalar pair loop, one pair at a time.
void portable_kernel(const PairOrigin& o, const std::uint32_t* js, int m, PairBlock& b) {
  for (int k = 0; k < m; ++k) {
    const std::uint32_t j = js[k];
    double dx = o.px[j] - o.xi;
    double dy = o.py[j] - o.yi;
    double dz = o.pz[j] - o.zi;
    if (o.image != nullptr) o.image->apply(dx, dy, dz);
    const double r2 = dx * dx + dy * dy + dz * dz;
    b.dx[k] = dx;
    b.dy[k] = dy;
    b.dz[k] = dz;
    b.r2[k] = r2;
    b.w[k] = o.radius / std::sqrt(r2) - 1.0;
  }
}

#if MPSOIL_HAVE_AVX2_PAIRS
// minimum_image() four lanes at a time: d - period * nearbyint(d / period),
// rounded in the current mode as nearbyint is.
__attribute__((target("avx2"))) inline __m256d minimum_image4(__m256d d, double period) {
  const __m256d p = _mm256_set1_pd(period);
  return _mm256_sub_pd(d, _mm256_mul_pd(p, _mm256_round_pd(_mm256_div_pd(d, p), _MM_FROUND_CUR_DIRECTION)));
}

// Four pairs a step. A block's last step repeats its last neighbour in the
// lanes past m (written, never read), so no lane reads outside the row.
// Loads stay scalar: gathers are slower than scalar loads on the CPUs
// measured (docs/PERFORMANCE.md, the row sums).
__attribute__((target("avx2"))) void avx2_kernel(const PairOrigin& o, const std::uint32_t* js, int m,
                                                 PairBlock& b) {
  const __m256d xi = _mm256_set1_pd(o.xi), yi = _mm256_set1_pd(o.yi), zi = _mm256_set1_pd(o.zi);
  const __m256d radius = _mm256_set1_pd(o.radius), one = _mm256_set1_pd(1.0);
  const double *px = o.px, *py = o.py, *pz = o.pz;
  for (int k = 0; k < m; k += 4) {
    const std::uint32_t j0 = js[k];
    const std::uint32_t j1 = k + 1 < m ? js[k + 1] : j0;
    const std::uint32_t j2 = k + 2 < m ? js[k + 2] : j1;
    const std::uint32_t j3 = k + 3 < m ? js[k + 3] : j2;
    __m256d dx = _mm256_sub_pd(_mm256_set_pd(px[j3], px[j2], px[j1], px[j0]), xi);
    __m256d dy = _mm256_sub_pd(_mm256_set_pd(py[j3], py[j2], py[j1], py[j0]), yi);
    // In 2-D every z is 0 (ParticleSet), and so is every dz: no loads.
    __m256d dz =
        o.planar ? _mm256_setzero_pd() : _mm256_sub_pd(_mm256_set_pd(pz[j3], pz[j2], pz[j1], pz[j0]), zi);
    if (o.image != nullptr) {
      const MinimumImage& im = *o.image;
      if (im.periodic[0]) dx = minimum_image4(dx, im.period[0]);
      if (im.periodic[1]) dy = minimum_image4(dy, im.period[1]);
      if (im.periodic[2]) dz = minimum_image4(dz, im.period[2]);
    }
    // (dx dx + dy dy) + dz dz, the scalar expression's order.
    const __m256d r2 =
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz));
    const __m256d w = _mm256_sub_pd(_mm256_div_pd(radius, _mm256_sqrt_pd(r2)), one);
    _mm256_store_pd(b.dx + k, dx);
    _mm256_store_pd(b.dy + k, dy);
    _mm256_store_pd(b.dz + k, dz);
    _mm256_store_pd(b.r2 + k, r2);
    _mm256_store_pd(b.w + k, w);
  }
}

PairKernelKind widest_on_cpu() {
  __builtin_cpu_init();  // may run before main (the static below)
  if (__builtin_cpu_supports("avx2")) return PairKernelKind::avx2;
  return PairKernelKind::portable;
}
#else
PairKernelKind widest_on_cpu() { return PairKernelKind::portable; }
#endif

PairGeometryKernel kernel_of(PairKernelKind kind) {
  switch (kind) {
#if MPSOIL_HAVE_AVX2_PAIRS
    case PairKernelKind::avx2:
      return avx2_kernel;
#else
    case PairKernelKind::avx2:
      return nullptr;
#endif
    case PairKernelKind::portable:
      return portable_kernel;
  }
  return portable_kernel;
}

const PairKernelKind kWidestOnCpu = widest_on_cpu();
std::atomic<PairKernelKind> g_kind{kWidestOnCpu};
std::atomic<PairGeometryKernel> g_kernel{kernel_of(kWidestOnCpu)};

}  // namespace

PairGeometryKernel pair_geometry_kernel() { return g_kernel.load(std::memory_order_relaxed); }

PairKernelKind pair_geometry_kind() { return g_kind.load(std::memory_order_relaxed); }

const char* pair_kernel_name(PairKernelKind kind) {
  switch (kind) {
    case PairKernelKind::avx2:
      return "avx2";
    case PairKernelKind::portable:
      return "portable";
  }
  return "portable";
}

PairGeometryKernel pair_geometry_kernel_of(PairKernelKind kind) {
  return static_cast<int>(kind) <= static_cast<int>(kWidestOnCpu) ? kernel_of(kind) : nullptr;
}

PairKernelKind limit_pair_geometry(PairKernelKind widest) {
  const PairKernelKind use =
      static_cast<int>(widest) < static_cast<int>(kWidestOnCpu) ? widest : kWidestOnCpu;
  g_kernel.store(kernel_of(use), std::memory_order_relaxed);
  return g_kind.exchange(use, std::memory_order_relaxed);
}

}  // namespace mpsoil
