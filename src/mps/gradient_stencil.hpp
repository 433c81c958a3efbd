#pragma once
// The corrected (least-squares) MPS gradient of a vector field at every
// fluid particle (Khayyer & Gotoh's corrective matrix):
//
//   L_i = sum_j (u_j - u_i) (x) a_ij,   a_ij = w_ij C_i x_ij / |x_ij|^2,
//   C_i = (sum_j w_ij x_ij (x) x_ij / |x_ij|^2)^-1,
//
// which is exact for linear fields at every particle, also at a free surface
// or a wall where the neighbourhood is one-sided — the property the
// consistent viscous stress (solver/consistent/stokes_step) and the shear rate of the
// Bingham model rest on. Stored once per step as flat pair arrays, with the
// reverse index that lets the adjoint (sum over the rows that use a
// particle) run as a gather, in parallel and without atomics.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "neighbors/neighbor_list.hpp"
#include "particles/particle_set.hpp"

namespace mpsoil {

class GradientStencil {
 public:
  // Rows are the fluid particles of `ps`; neighbours are all particles
  // (fluid, wall, dummy) within `radius`.
  void build(const ParticleSet& ps, const NeighborList& nl, double radius);

  std::size_t rows() const { return row_particle_.size(); }
  std::uint32_t row_particle(std::size_t r) const { return row_particle_[r]; }
  // The particle's row, or kNoRow if it is not a fluid particle.
  std::uint32_t row_of(std::size_t particle) const { return row_of_[particle]; }
  static constexpr std::uint32_t kNoRow = 0xffffffffu;

  // Pairs of row r: [begin(r), end(r)).
  std::size_t begin(std::size_t r) const { return offsets_[r]; }
  std::size_t end(std::size_t r) const { return offsets_[r + 1]; }
  std::uint32_t neighbor(std::size_t k) const { return nbr_[k]; }
  const std::array<double, 3>& a(std::size_t k) const { return a_[k]; }
  const std::array<double, 3>& x(std::size_t k) const { return x_[k]; }
  double weight(std::size_t k) const { return w_[k]; }
  // a_ii = -sum_j a_ij: the row's own coefficient.
  const std::array<double, 3>& self(std::size_t r) const { return self_[r]; }
  // sum_j w_ij |x_ij|^2 of row r (the scale of the stabilisation term).
  double weighted_r2(std::size_t r) const { return wr2_[r]; }

  // Pairs (k) whose neighbour is particle p: [rev_begin(p), rev_end(p)).
  std::size_t rev_begin(std::size_t p) const { return rev_offsets_[p]; }
  std::size_t rev_end(std::size_t p) const { return rev_offsets_[p + 1]; }
  std::uint32_t rev_pair(std::size_t q) const { return rev_pairs_[q]; }
  // The row a pair belongs to.
  std::uint32_t pair_row(std::size_t k) const { return pair_row_[k]; }

  // Velocity gradient L (row-major 3x3, L[a][b] = d u_a / d x_b) of row r.
  std::array<double, 9> velocity_gradient(const ParticleSet& ps, std::size_t r) const;

 private:
  std::vector<std::uint32_t> row_particle_, row_of_;
  std::vector<std::size_t> offsets_;
  std::vector<std::uint32_t> nbr_, pair_row_;
  std::vector<std::array<double, 3>> a_, x_, self_;
  std::vector<double> w_, wr2_;
  std::vector<std::size_t> rev_offsets_;
  std::vector<std::uint32_t> rev_pairs_;
};

// sqrt(2 D:D) of every particle from the corrected gradient; zero for
// non-fluid particles. `out` is resized to ps.size().
void shear_rates(const ParticleSet& ps, const GradientStencil& st, std::vector<double>& out);

// sqrt(2 D:D) of a velocity gradient L (row-major 3x3).
double shear_rate_of(const std::array<double, 9>& L);

}  // namespace mpsoil
