#pragma once
// The geometry of a block of pairs (i, j): x_ij = x_j - x_i (minimum image
// on periodic axes), r_ij^2 and the weight R / r_ij - 1, for up to
// PairBlock::kSize listed neighbours of one particle at a time. The pair
// loop (pair_loop.hpp) fills a block and then runs its operator over it.
//
// Why blocks: in the pair loops a square root and a division a pair, one
// after the other, set the pace (perf on the explicit viscosity, 2-D dam
// break: the samples sit behind sqrtsd and divsd). Computed four pairs at a
// time with AVX2, they keep the divider busy a quarter as long a pair.
// (Eight at a time with AVX-512 was slower on the Zen 5 measured: building
// the 512-bit vectors from scalar loads costs more than the divider saves;
// docs/PERFORMANCE.md.) Each lane does
// the scalar expression's operations in its order (no fused multiply-add),
// and IEEE square root and division are correctly rounded in every width,
// so the values are bit for bit those of the scalar code; a unit test
// compares both kernels.
//
// Lanes whose r^2 is 0 or at least R^2 are filled too (w is then inf or
// below zero): the caller skips them, as the scalar loop did.
#include <cstdint>

#include "neighbors/domain.hpp"

namespace mpsoil {

struct PairBlock {
  static constexpr int kSize = 32;  // a 2-D row at R = 3.1 l0 holds ~29
  alignas(64) double dx[kSize];
  alignas(64) double dy[kSize];
  alignas(64) double dz[kSize];
  alignas(64) double r2[kSize];
  alignas(64) double w[kSize];
};

// Where particle i sits and what the block needs of the particle set.
struct PairOrigin {
  const double* px;
  const double* py;
  const double* pz;
  double xi, yi, zi;
  double radius;              // R of the weight
  const MinimumImage* image;  // nullptr: no periodic axis
  bool planar;                // 2-D: every z is 0
};

// Fills b.dx..b.w[0, m) for the neighbours js[0, m), m <= PairBlock::kSize.
using PairGeometryKernel = void (*)(const PairOrigin& o, const std::uint32_t* js, int m, PairBlock& b);

enum class PairKernelKind { portable, avx2 };

// The kernel for this CPU: AVX2 (four pairs a step) where it has it, else
// the portable scalar one, capped by limit_pair_geometry(). Read once per
// row.
PairGeometryKernel pair_geometry_kernel();
// The widest kind pair_geometry_kernel() uses now.
PairKernelKind pair_geometry_kind();
const char* pair_kernel_name(PairKernelKind kind);

// For tests and comparisons: a given kernel, or nullptr where this build or
// CPU lacks it; and a cap on the kind pair_geometry_kernel() picks (returns
// the previous cap).
PairGeometryKernel pair_geometry_kernel_of(PairKernelKind kind);
PairKernelKind limit_pair_geometry(PairKernelKind widest);

}  // namespace mpsoil
