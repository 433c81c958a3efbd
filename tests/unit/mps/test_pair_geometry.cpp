// The pair-geometry kernels (src/mps/pair_geometry.hpp): the AVX2 kernel
// keeps the same pairs as the portable one, in the same order, with bit for
// bit the same values, on random positions and periodic images, in blocks
// of every length; and the pair loop gives the row sums of the scalar loop
// it replaced with either, in rows of one block and of several.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <random>
#include <vector>

#include "mps/pair_geometry.hpp"
#include "mps/pair_loop.hpp"
#include "neighbors/cell_grid.hpp"
#include "neighbors/neighbor_list.hpp"
#include "particles/particle_set.hpp"

using namespace mpsoil;

namespace {

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

void expect_same_block(const PairBlock& a, int kept_a, const PairBlock& b, int kept_b) {
  ASSERT_EQ(kept_a, kept_b);
  for (int k = 0; k < kept_a; ++k) {
    EXPECT_EQ(a.j[k], b.j[k]) << "j, slot " << k;
    EXPECT_TRUE(same_bits(a.dx[k], b.dx[k])) << "dx, slot " << k;
    EXPECT_TRUE(same_bits(a.dy[k], b.dy[k])) << "dy, slot " << k;
    EXPECT_TRUE(same_bits(a.dz[k], b.dz[k])) << "dz, slot " << k;
    EXPECT_TRUE(same_bits(a.r2[k], b.r2[k])) << "r2, slot " << k;
    EXPECT_TRUE(same_bits(a.w[k], b.w[k])) << "w, slot " << k;
  }
}

// Guard that restores the kernel choice whatever a test does.
struct KernelCap {
  PairKernelKind before;
  explicit KernelCap(PairKernelKind kind) : before(limit_pair_kernels(kind)) {}
  ~KernelCap() { limit_pair_kernels(before); }
};

}  // namespace

TEST(PairGeometry, KernelsKeepThePairsInsideTheRadiusInRowOrder) {
  // Neighbours at r = 0.5, 1 (the cut-off: out), 0 (the particle itself:
  // out), 0.3 and 2 (out).
  const double px[5] = {0.0, 0.3, 1.0, 0.0, 2.0}, py[5] = {0.0, 0.4, 0.0, 0.3, 0.0}, pz[5] = {};
  const std::uint32_t js[5] = {1, 2, 0, 3, 4};
  const PairOrigin o{px, py, pz, 0.0, 0.0, 0.0, 1.0, nullptr, true};
  for (const PairKernelKind kind : {PairKernelKind::portable, PairKernelKind::avx2}) {
    const PairKernels* kernels = pair_kernels_of(kind);
    if (kernels == nullptr) continue;
    SCOPED_TRACE(pair_kernel_name(kind));
    PairBlock d;
    kernels->dense(o, js, 5, d);
    EXPECT_DOUBLE_EQ(d.r2[1], 1.0);  // every lane, kept or not
    EXPECT_EQ(d.r2[2], 0.0);
    EXPECT_DOUBLE_EQ(d.w[3], 1.0 / 0.3 - 1.0);
    PairBlock b;
    ASSERT_EQ(kernels->packed(o, js, 5, b), 2);
    EXPECT_EQ(b.j[0], 1u);
    EXPECT_DOUBLE_EQ(b.r2[0], 0.25);
    EXPECT_DOUBLE_EQ(b.w[0], 1.0);  // R / r - 1 = 1 / 0.5 - 1
    EXPECT_EQ(b.j[1], 3u);
    EXPECT_DOUBLE_EQ(b.dy[1], 0.3);
    EXPECT_DOUBLE_EQ(b.w[1], 1.0 / 0.3 - 1.0);
  }
}

TEST(PairGeometry, Avx2KernelMatchesPortableBitForBit) {
  const PairKernels* wide = pair_kernels_of(PairKernelKind::avx2);
  if (wide == nullptr) GTEST_SKIP() << "this build or CPU has no AVX2";
  const PairKernels* portable = pair_kernels_of(PairKernelKind::portable);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-0.7, 1.7);
  const std::size_t n = 4096;
  std::vector<double> x(n), y(n), z(n), zero(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = pos(rng);
    y[i] = pos(rng);
    z[i] = pos(rng);
  }
  Domain domain;
  domain.hi = {1.0, 1.0, 1.0};
  domain.periodic = {true, false, true};
  const MinimumImage image(domain);
  std::size_t lanes = 0, kept = 0;
  for (const bool planar : {false, true}) {
    for (const MinimumImage* im : {static_cast<const MinimumImage*>(nullptr), &image}) {
      for (int trial = 0; trial < 200; ++trial) {
        const std::size_t i = rng() % n;
        const PairOrigin o{x.data(),
                           y.data(),
                           planar ? zero.data() : z.data(),
                           x[i],
                           y[i],
                           planar ? 0.0 : z[i],
                           0.05 + 0.3 * static_cast<double>(trial % 7),
                           im,
                           planar};
        for (int m = 1; m <= PairBlock::kSize; ++m) {
          std::vector<std::uint32_t> js(static_cast<std::size_t>(m));
          for (auto& j : js) j = static_cast<std::uint32_t>(rng() % n);
          js[0] = static_cast<std::uint32_t>(i);  // a coincident pair too
          PairBlock a, b;
          wide->dense(o, js.data(), m, a);
          portable->dense(o, js.data(), m, b);
          for (int k = 0; k < m; ++k) a.j[k] = b.j[k] = js[static_cast<std::size_t>(k)];
          expect_same_block(a, m, b, m);
          const int kept_a = wide->packed(o, js.data(), m, a);
          const int kept_b = portable->packed(o, js.data(), m, b);
          expect_same_block(a, kept_a, b, kept_b);
          lanes += static_cast<std::size_t>(m);
          kept += static_cast<std::size_t>(kept_b);
          if (::testing::Test::HasFailure()) return;
        }
      }
    }
  }
  EXPECT_GT(lanes, 100000u);
  // Both kept and dropped pairs were compared: the radii keep some of them.
  EXPECT_GT(kept, lanes / 20);
  EXPECT_LT(kept, lanes - lanes / 20);
}

TEST(PairGeometry, PairLoopGivesTheScalarLoopsSumsWithEitherKernel) {
  if (pair_kernels_of(PairKernelKind::avx2) == nullptr) GTEST_SKIP() << "this build or CPU has no AVX2";
  for (const int dim : {2, 3}) {
    for (const bool periodic : {false, true}) {
      SCOPED_TRACE(::testing::Message() << "dim " << dim << ", periodic " << periodic);
      std::mt19937_64 rng(3 + static_cast<unsigned>(dim));
      std::uniform_real_distribution<double> u(0.0, 1.0);
      ParticleSet ps(dim);
      const std::size_t n = dim == 2 ? 6000 : 5000;
      for (std::size_t i = 0; i < n; ++i)
        ps.add(Vec3{u(rng), u(rng), dim == 3 ? u(rng) : 0.0}, ParticleRole::Fluid, 0, 0);
      // Rows of ~47 entries in 2-D and ~86 in 3-D: more than a block
      // (PairBlock::kSize) in 3-D, so a row's blocks follow one another.
      const double radius = dim == 2 ? 0.05 : 0.16;
      Domain domain;
      domain.hi = {1.0, 1.0, 1.0};
      domain.periodic = {periodic, false, false};
      CellGrid grid;
      grid.build(ps, radius, &domain);
      NeighborList nl;
      nl.build(ps, grid, radius, 0.5 * radius);
      // Row sums of the kinds the operators take, at the full radius and
      // at the near one (the near rows), in the row order of the list.
      // kind = nullopt: the reference, the scalar loop the pair loop replaced
      // (every full-row entry, filtered and weighted one at a time).
      auto sums = [&](std::optional<PairKernelKind> kind) {
        const KernelCap cap(kind.value_or(PairKernelKind::portable));
        std::vector<double> out;
        std::size_t pairs = 0;
        // Dense blocks (the full radius; the near rows), packed ones (0.6).
        for (const double R : {radius, 0.5 * radius, 0.8 * radius, 0.6 * radius}) {
          for (std::size_t i = 0; i < n; ++i) {
            double sw = 0, sx = 0, sy = 0, sz = 0;
            auto add = [&](std::uint32_t j, double dx, double dy, double dz, double r2, double w) {
              sw += w * static_cast<double>(j % 3 + 1);
              sx += w * dx / r2;
              sy += w * dy / r2;
              sz += w * dz / r2;
              ++pairs;
            };
            if (!kind) {
              const MinimumImage& image = nl.image();
              for (const std::uint32_t j : nl.neighbors(i)) {
                double dx = ps.x[j] - ps.x[i], dy = ps.y[j] - ps.y[i], dz = ps.z[j] - ps.z[i];
                image.apply(dx, dy, dz);
                const double r2 = dx * dx + dy * dy + dz * dz;
                if (r2 < R * R && r2 > 0.0) add(j, dx, dy, dz, r2, R / std::sqrt(r2) - 1.0);
              }
            } else if (periodic) {
              for_each_pair<true>(ps, nl, i, R, add);
            } else {
              for_each_pair<false>(ps, nl, i, R, add);
            }
            out.insert(out.end(), {sw, sx, sy, sz});
          }
        }
        EXPECT_GT(pairs, 100000u);
        if (dim == 3) {
          EXPECT_GT(nl.total(), static_cast<std::size_t>(PairBlock::kSize) * n);
        }
        return out;
      };
      const std::vector<double> reference = sums(std::nullopt);
      for (const PairKernelKind kind : {PairKernelKind::portable, PairKernelKind::avx2}) {
        SCOPED_TRACE(pair_kernel_name(kind));
        const std::vector<double> got = sums(kind);
        ASSERT_EQ(got.size(), reference.size());
        EXPECT_EQ(std::memcmp(got.data(), reference.data(), got.size() * sizeof(double)), 0);
      }
    }
  }
}
