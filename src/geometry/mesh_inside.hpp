#pragma once
// Which lattice points lie inside a triangle mesh — exactly, also for points
// on faces, edges and vertices.
//
// Method: ray crossings along lattice columns with exact arithmetic. Every
// vertex is snapped to an integer grid of l0/65536 about the lattice origin
// (lattice points lie on that grid exactly; a vertex moves by at most
// 8e-6 l0). A column (a vertical line through lattice points) crosses a
// triangle if the column's (x, y) lies in the triangle's projection; that
// test uses exact integer orientation predicates, and a point exactly on an
// edge or vertex of the projection is decided by simulation of simplicity
// (the point is taken as moved by (ε, ε²)), so a column through a shared edge
// or vertex crosses exactly one of the triangles there. Each crossing counts
// +1 where the triangle faces up and −1 where it faces down; the winding
// number of a point is the sum of the crossings above it (decided exactly,
// with rational arithmetic), and a point is inside when it is ≥ 1. For a
// closed, outward-oriented mesh this is the exact generalised winding number.
//
// A point exactly on the surface follows the half-open convention of
// geometry/shapes.hpp: on a face whose outside is towards −x, −y or −z it is
// inside, on one facing +x, +y or +z it is outside (a mesh of a box thus gives
// exactly the points of the Box shape).
//
// Open meshes (allowed by the scenario): the winding number is averaged over
// six rays (±x, ±y, ±z), and a point is inside when that average is ≥ 1/2; a
// hole then leaks only into the few columns through it. For closed meshes
// the six rays agree, so the result is the same.
//
// Cost: one pass over the triangles, each visiting the lattice columns of its
// projected bounding box, then one pass over the points: O(T + columns hit +
// N) for T triangles and N points, in parallel (OpenMP).
#include <array>
#include <cstdint>
#include <vector>

#include "geometry/lattice.hpp"
#include "geometry/triangle_mesh.hpp"

namespace mpsoil {

class MeshInside {
 public:
  // Throws InputError if the mesh reaches farther than 2^20 l0 from the lattice origin.
  MeshInside(const TriangleMesh& mesh, const Lattice& lattice, bool open_mesh);

  // One byte per point of `block` (x fastest, then y, then z): 1 inside, 0 outside.
  std::vector<unsigned char> block_mask(const LatticeBlock& block) const;

  // Any point, by the same rule, testing the triangles whose projection's
  // bounding box holds the point (a bucket grid per ray axis): for points
  // that are not lattice points, and as an independent check in tests.
  bool contains(const Vec3& p) const;

  using Int = std::int64_t;
  using Point = std::array<Int, 3>;

 private:
  Point snap(const Vec3& p, bool mesh_vertex) const;

  // Triangles by the cell of their projected bounding box, for one ray axis.
  struct Buckets {
    Int origin_a = 0, origin_b = 0, cell = 1;
    std::int64_t na = 0, nb = 0;
    std::vector<std::uint64_t> start;  // CSR over na x nb cells
    std::vector<std::uint32_t> triangles;
  };
  Buckets make_buckets(std::size_t pass) const;

  Lattice lattice_;
  bool open_;
  std::array<Buckets, 3> buckets_;
  double quantum_;
  std::vector<Point> vertices_;
  std::vector<std::array<std::uint32_t, 3>> triangles_;
};

}  // namespace mpsoil
