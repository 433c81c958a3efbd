#include "mps/operators.hpp"
#include "mps/pair_loop.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>
#include <type_traits>

#include <fmt/format.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace mpsoil {

namespace {

void check_common(std::string_view op, const ParticleSet& ps, const NeighborList& nl, double R) {
  if (nl.size() != ps.size()) {
    throw std::invalid_argument(fmt::format("{}: the neighbour list has {} particles, the set {}; rebuild the list",
                                            op, nl.size(), ps.size()));
  }
  if (!(R > 0.0) || R > nl.radius()) {
    throw std::invalid_argument(
        fmt::format("{}: kernel radius {} is not in (0, {}], the radius the list was built for", op, R, nl.radius()));
  }
}

void check_size(std::string_view op, std::string_view what, std::size_t got, std::size_t want, bool may_be_empty) {
  if (got == want || (may_be_empty && got == 0)) return;
  throw std::invalid_argument(fmt::format("{}: {} has {} entries, expected {}", op, what, got, want));
}

void check_positive(std::string_view op, std::string_view what, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument(fmt::format("{}: {} must be positive, got {}", op, what, v));
}

// Calls f(j, dx, dy, dz, r2, w) for the listed neighbours j of i, with
// w = w(r_ij) for 0 < r_ij < R and w = 0 otherwise; for a pair outside that
// range r2 is passed as 1, so that bodies dividing by r2 need no branch and
// add exact zeros (which leaves every sum bit-for-bit unchanged). The r2
// expression matches the neighbour search, so a list built for exactly R
// keeps every pair.
//
// The cost per pair is the square root and the division of the weight, and
// both go to the same divider unit: pairs are taken two at a time with SSE2
// (packed sqrt/div are correctly rounded like the scalar ones, so the results
// are identical to the scalar tail's).
// The solver's passes use for_each_pair (pair_loop.hpp), whose blocks go four
// pairs at a time with AVX2. The number density keeps this inline loop, whose
// body is one add: on the short near rows of 2-D (~13 entries) the blocks'
// call and stores cost more than the wider divide saves, and in 3-D (r_nd
// over rows built to r_lap) the packed blocks cost more still (the
// neighbour phase of the dam breaks, scripts/bench-phases.sh; bench
// BM_NumberDensity in bench/bench_kernels.cpp).
template <bool Periodic, class F>
inline void for_weighted(const ParticleSet& ps, const NeighborList& nl, std::size_t i, double R, F&& f) {
  const double* px = ps.x.data();
  const double* py = ps.y.data();
  const double* pz = ps.z.data();
  const double xi = px[i], yi = py[i], zi = pz[i];
  const double r2max = R * R;
  const MinimumImage& image = nl.image();
  const std::span<const std::uint32_t> nb = nl.neighbors_within(i, R);
  const std::size_t m = nb.size();
  std::size_t k = 0;
#if defined(__SSE2__)
  if constexpr (!Periodic) {
    const __m128d vx = _mm_set1_pd(xi), vy = _mm_set1_pd(yi), vz = _mm_set1_pd(zi);
    const __m128d vr2 = _mm_set1_pd(r2max), vR = _mm_set1_pd(R), one = _mm_set1_pd(1.0), zero = _mm_setzero_pd();
    for (; k + 2 <= m; k += 2) {
      const std::uint32_t j0 = nb[k], j1 = nb[k + 1];
      const __m128d dx = _mm_sub_pd(_mm_set_pd(px[j1], px[j0]), vx);
      const __m128d dy = _mm_sub_pd(_mm_set_pd(py[j1], py[j0]), vy);
      const __m128d dz = _mm_sub_pd(_mm_set_pd(pz[j1], pz[j0]), vz);
      const __m128d r2 = _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), _mm_mul_pd(dz, dz));
      const __m128d in = _mm_and_pd(_mm_cmplt_pd(r2, vr2), _mm_cmpgt_pd(r2, zero));
      // Outside lanes may hold R/0 = inf before the mask; the AND makes them 0.
      const __m128d w = _mm_and_pd(in, _mm_sub_pd(_mm_div_pd(vR, _mm_sqrt_pd(r2)), one));
      const __m128d r2s = _mm_or_pd(_mm_and_pd(in, r2), _mm_andnot_pd(in, one));
      const auto hi = [](__m128d v) { return _mm_cvtsd_f64(_mm_unpackhi_pd(v, v)); };
      f(j0, _mm_cvtsd_f64(dx), _mm_cvtsd_f64(dy), _mm_cvtsd_f64(dz), _mm_cvtsd_f64(r2s), _mm_cvtsd_f64(w));
      f(j1, hi(dx), hi(dy), hi(dz), hi(r2s), hi(w));
    }
  }
#endif
  for (; k < m; ++k) {
    const std::uint32_t j = nb[k];
    double dx = px[j] - xi;
    double dy = py[j] - yi;
    double dz = pz[j] - zi;
    if constexpr (Periodic) image.apply(dx, dy, dz);
    const double r2 = dx * dx + dy * dy + dz * dz;
    if (r2 < r2max && r2 > 0.0) {
      f(j, dx, dy, dz, r2, R / std::sqrt(r2) - 1.0);
    } else {
      f(j, dx, dy, dz, 1.0, 0.0);
    }
  }
}

}  // namespace

void number_density(const ParticleSet& ps, const NeighborList& nl, double R, std::span<double> n) {
  constexpr std::string_view op = "number_density";
  check_common(op, ps, nl, R);
  check_size(op, "output", n.size(), ps.size(), false);
  for_each_row(ps.size(), nl, [&](std::size_t i, auto periodic) {
    double sum = 0.0;
    for_weighted<decltype(periodic)::value>(ps, nl, i, R,
                                            [&](std::uint32_t, double, double, double, double, double w) { sum += w; });
    n[i] = sum;
  });
}

void gradient(const ParticleSet& ps, const NeighborList& nl, double R, double n0, std::span<const double> phi,
              std::span<double> gx, std::span<double> gy, std::span<double> gz) {
  constexpr std::string_view op = "gradient";
  check_common(op, ps, nl, R);
  check_positive(op, "n0", n0);
  const std::size_t np = ps.size();
  const bool three = ps.dimension() == 3;
  check_size(op, "phi", phi.size(), np, false);
  check_size(op, "gx", gx.size(), np, false);
  check_size(op, "gy", gy.size(), np, false);
  check_size(op, "gz", gz.size(), np, !three);
  const double scale = ps.dimension() / n0;
  const bool write_z = !gz.empty();
  for_each_row(ps.size(), nl, [&](std::size_t i, auto periodic) {
    const double phi_i = phi[i];
    double sx = 0.0, sy = 0.0, sz = 0.0;
    for_weighted<decltype(periodic)::value>(ps, nl, i, R,
                                            [&](std::uint32_t j, double dx, double dy, double dz, double r2, double w) {
                                              const double f = (phi[j] - phi_i) * w / r2;
                                              sx += f * dx;
                                              sy += f * dy;
                                              sz += f * dz;
                                            });
    gx[i] = scale * sx;
    gy[i] = scale * sy;
    if (write_z) gz[i] = three ? scale * sz : 0.0;
  });
}

void laplacian(const ParticleSet& ps, const NeighborList& nl, double R, double n0, double lambda,
               std::span<const double> phi, std::span<double> out) {
  constexpr std::string_view op = "laplacian";
  check_common(op, ps, nl, R);
  check_positive(op, "n0", n0);
  check_positive(op, "lambda", lambda);
  check_size(op, "phi", phi.size(), ps.size(), false);
  check_size(op, "output", out.size(), ps.size(), false);
  const double scale = 2.0 * ps.dimension() / (n0 * lambda);
  for_each_row(ps.size(), nl, [&](std::size_t i, auto periodic) {
    const double phi_i = phi[i];
    double sum = 0.0;
    for_weighted<decltype(periodic)::value>(
        ps, nl, i, R, [&](std::uint32_t j, double, double, double, double, double w) { sum += (phi[j] - phi_i) * w; });
    out[i] = scale * sum;
  });
}

void divergence(const ParticleSet& ps, const NeighborList& nl, double R, double n0, std::span<const double> ux,
                std::span<const double> uy, std::span<const double> uz, std::span<double> out) {
  constexpr std::string_view op = "divergence";
  check_common(op, ps, nl, R);
  check_positive(op, "n0", n0);
  const std::size_t np = ps.size();
  const bool three = ps.dimension() == 3;
  check_size(op, "ux", ux.size(), np, false);
  check_size(op, "uy", uy.size(), np, false);
  check_size(op, "uz", uz.size(), np, !three);
  check_size(op, "output", out.size(), np, false);
  const double scale = ps.dimension() / n0;
  for_each_row(ps.size(), nl, [&](std::size_t i, auto periodic) {
    const double uxi = ux[i], uyi = uy[i];
    const double uzi = three ? uz[i] : 0.0;
    double sum = 0.0;
    for_weighted<decltype(periodic)::value>(
        ps, nl, i, R, [&](std::uint32_t j, double dx, double dy, double dz, double r2, double w) {
          double dot = (ux[j] - uxi) * dx + (uy[j] - uyi) * dy;
          if (three) dot += (uz[j] - uzi) * dz;
          sum += dot * w / r2;
        });
    out[i] = scale * sum;
  });
}

}  // namespace mpsoil
