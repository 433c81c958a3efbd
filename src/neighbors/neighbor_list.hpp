#pragma once
// Neighbour list in compressed-row form, built once per step from a CellGrid
// for the largest radius any operator of the step uses; the operators then
// filter by their own (smaller or equal) radius.
//
// Criterion: j is a neighbour of i iff j != i and r_ij < radius, strictly,
// with r_ij^2 = dx*dx + dy*dy + dz*dz of the minimum-image displacement
// x_j - x_i. Strict because the MPS weight w(r) = R/r - 1 vanishes at r = R,
// so a pair exactly at the cut-off contributes nothing and only costs memory.
// The list is full (i lists j and j lists i): every operator then gathers
// into its own particle only, in parallel, without atomics. The neighbours of
// i come in increasing index order when the grid sorted the set.
//
// Storage: one contiguous block per build thread, each holding the rows of a
// contiguous range of particles. Writing the rows where they are produced
// avoids both a second counting pass and a copy into one array (which would
// need the list's memory twice); neighbors(i) hides the split.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "neighbors/cell_grid.hpp"
#include "neighbors/domain.hpp"
#include "particles/particle_set.hpp"

namespace mpsoil {

class NeighborList {
 public:
  // Lists, for every particle, the particles within `radius` (strict, see
  // above). `grid` must have been built from `ps` as it is now, with
  // radius <= grid.max_radius(); throws std::invalid_argument otherwise.
  void build(const ParticleSet& ps, const CellGrid& grid, double radius);

  // Indices of the neighbours of particle i.
  std::span<const std::uint32_t> neighbors(std::size_t i) const {
    const Segment& s = segments_[segment_of(i)];
    return {s.data.get() + (offsets_[i] - s.base), static_cast<std::size_t>(offsets_[i + 1] - offsets_[i])};
  }
  std::size_t count(std::size_t i) const { return static_cast<std::size_t>(offsets_[i + 1] - offsets_[i]); }

  std::size_t size() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }  // particles
  std::size_t total() const { return offsets_.empty() ? 0 : static_cast<std::size_t>(offsets_.back()); }  // entries
  double radius() const { return radius_; }
  int dimension() const { return dim_; }
  // Minimum-image convention of the grid the list was built from; operators
  // apply it to x_j - x_i.
  const MinimumImage& image() const { return image_; }

  // Bytes held (capacity, not size).
  std::size_t memory_bytes() const;

 private:
  // A growable block that is never value-initialised: rows are written once,
  // straight after the capacity check, so zeroing would be wasted bandwidth.
  struct Segment {
    std::unique_ptr<std::uint32_t[]> data;
    std::size_t capacity = 0;
    std::uint64_t base = 0;       // global offset of the first entry
    std::size_t first = 0;        // first particle of the segment
  };

  std::size_t segment_of(std::size_t i) const {
    // Segments split the particles evenly, so i * S / n is at most one or
    // two segments off (empty segments exist when n < S).
    std::size_t t = i * segments_.size() / size();
    while (t + 1 < segments_.size() && i >= segments_[t + 1].first) ++t;
    return t;
  }

  int dim_ = 3;
  double radius_ = 0.0;
  MinimumImage image_;
  std::vector<std::uint64_t> offsets_;  // n + 1 global row offsets
  std::vector<Segment> segments_;
};

}  // namespace mpsoil
