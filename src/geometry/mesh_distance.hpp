#pragma once
// Distance from a point to the surface of a triangle mesh, up to a reach:
// what numbers the wall layers of a body made from a mesh (a point inside at
// depth d is in layer floor(d / l0), see geometry/body_builder.hpp).
//
// A uniform grid of cells, each listing the triangles that come within
// `reach` of some point of the cell, so a query tests only its own cell.
// For a point inside a convex mesh the distance equals the distance to the
// nearest face plane, so a mesh of a box gives the layers of the Box shape.
#include <array>
#include <cstdint>
#include <vector>

#include "geometry/triangle_mesh.hpp"

namespace mpsoil {

// Euclidean distance from p to the triangle (a, b, c).
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

class MeshDistance {
 public:
  // reach > 0 [same unit as the mesh].
  MeshDistance(const TriangleMesh& mesh, double reach);

  // Distance from p to the nearest triangle if it is below `reach`, else reach.
  double distance(const Vec3& p) const;

  // The triangles within distance r ≤ reach of p, in index order.
  std::vector<std::uint32_t> triangles_within(const Vec3& p, double r) const;

 private:
  // Cell of p, or SIZE_MAX outside the grid (farther than reach from every triangle).
  std::size_t cell_of(const Vec3& p) const;

  const TriangleMesh& mesh_;
  double reach_;
  double cell_;
  Vec3 origin_{};
  std::array<std::int64_t, 3> cells_{};
  std::vector<std::uint64_t> start_;  // CSR over cells
  std::vector<std::uint32_t> triangles_;
};

}  // namespace mpsoil
