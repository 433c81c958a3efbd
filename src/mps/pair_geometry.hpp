#pragma once
// The geometry of a block of pairs (i, j): x_ij = x_j - x_i (minimum image
// on periodic axes), r_ij^2 and the weight R / r_ij - 1, for up to
// PairBlock::kSize listed neighbours of one particle at a time; the pair
// loop (pair_loop.hpp) then runs its operator over the block.
//
// Why: in the pair loops a square root and a division a pair, one after the
// other, set the pace (perf on the explicit viscosity, 2-D dam break: the
// samples sit behind sqrtsd and divsd). The AVX2 kernels take them four
// pairs at a time. Two kinds: `dense` for rows whose entries nearly all lie
// within R (the full rows at r_lap, the near rows at r_nd), `packed` for a
// radius well inside the row's (3-D passes at r_nd over rows built to r_lap
// keep ~30 % of the entries): it tests four pairs at a time, packs the kept
// ones to the front (a permutation per mask, like the list's row scan) and
// takes roots and divisions for those only. Packing every row cost more
// than it saved on the 2-D passes (docs/PERFORMANCE.md). (Eight lanes with AVX-512 were slower on the Zen 5
// measured: building 512-bit vectors from scalar loads cost more than the divider saved;
// docs/PERFORMANCE.md.)
//
// Each lane does the scalar expression's operations in its order (no fused
// multiply-add), IEEE square root and division are correctly rounded in
// every width, and packing keeps the order: the pairs and their values are
// bit for bit those of the scalar loop; a unit test compares the kernels.
#include <cstdint>

#include "neighbors/domain.hpp"

namespace mpsoil {

struct PairBlock {
  static constexpr int kSize = 64;  // entries of the row per kernel call
  // Four slots of slack: the packed stores write four lanes at the cursor.
  static constexpr int kSlots = kSize + 4;
  alignas(64) std::uint32_t j[kSlots];
  alignas(64) double dx[kSlots];
  alignas(64) double dy[kSlots];
  alignas(64) double dz[kSlots];
  alignas(64) double r2[kSlots];
  alignas(64) double w[kSlots];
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

// x_ij = x_j - x_i (minimum image where o.image) and r^2 for one pair: the
// scalar expression that every pair path (and every lane of the AVX2
// kernels) evaluates, in this order.
inline double pair_offset(const PairOrigin& o, std::uint32_t j, double& dx, double& dy, double& dz) {
  dx = o.px[j] - o.xi;
  dy = o.py[j] - o.yi;
  dz = o.pz[j] - o.zi;
  if (o.image != nullptr) o.image->apply(dx, dy, dz);
  return dx * dx + dy * dy + dz * dz;
}

// Both kernels take the neighbours js[0, m), m <= PairBlock::kSize.
// dense fills b.dx .. b.w[0, m) for every one (r^2 may be 0 or beyond R^2,
// w is then inf or negative: the caller filters, as the scalar loop did);
// for rows whose entries nearly all lie within R.
using DensePairKernel = void (*)(const PairOrigin& o, const std::uint32_t* js, int m, PairBlock& b);
// packed keeps those with 0 < r^2 < R^2, in order, in b.j, b.dx .. b.w[0,
// kept), and returns kept; for a radius well inside the row's.
using PackedPairKernel = int (*)(const PairOrigin& o, const std::uint32_t* js, int m, PairBlock& b);
struct PairKernels {
  DensePairKernel dense;
  PackedPairKernel packed;
};

enum class PairKernelKind { portable, avx2 };

// The kernels for this CPU: AVX2 (four pairs a step) where it has it, else
// the portable scalar ones, capped by limit_pair_kernels(). Read once per
// row.
const PairKernels& pair_kernels();
// The kind pair_kernels() gives now.
PairKernelKind pair_kernel_kind();
const char* pair_kernel_name(PairKernelKind kind);

// For tests and comparisons: the kernels of a kind, or nullptr where this
// build or CPU lacks them; and a cap on the kind pair_kernels() gives
// (returns the kind it gave before).
const PairKernels* pair_kernels_of(PairKernelKind kind);
PairKernelKind limit_pair_kernels(PairKernelKind widest);

}  // namespace mpsoil
