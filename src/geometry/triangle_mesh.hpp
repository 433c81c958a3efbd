#pragma once
// Triangle meshes as they move through CAD import (geometry/stl_reader,
// mesh_check, mesh_import): a soup of triangles as read from a file, and an
// indexed mesh whose shared corners are one vertex, so edges can be matched.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec.hpp"

namespace mpsoil {

using Triangle = std::array<Vec3, 3>;

// Triangles as a file lists them, in the file's coordinates and vertex order.
struct TriangleSoup {
  std::vector<Triangle> triangles;
  // ASCII files: the line of each triangle's 'facet' keyword; empty for binary files.
  std::vector<std::uint32_t> lines;
  bool binary = false;

  // Where triangle t (0-based) is, for messages: "triangle 12 (line 80)" or "triangle 12".
  std::string where(std::size_t t) const;
};

// Vertices shared by index. Vertex order (v0, v1, v2) counter-clockwise seen
// from outside means an outward normal (v1 − v0) × (v2 − v0).
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;

  Triangle corners(std::size_t t) const {
    const auto& f = triangles[t];
    return {vertices[f[0]], vertices[f[1]], vertices[f[2]]};
  }
};

inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

}  // namespace mpsoil
