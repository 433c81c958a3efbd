#pragma once
// Checks a triangle soup before any particle is made from it, and turns it
// into an indexed mesh (geometry/triangle_mesh.hpp):
//   * non-finite coordinates (NaN, ±inf);
//   * degenerate triangles: two corners the same point (dropped: they have no
//     edges of their own) or three collinear corners (kept: their edges close
//     the surface, and they enclose nothing);
//   * closed: every edge is shared by exactly two triangles — edges used once
//     are holes, edges used three or more times are non-manifold;
//   * consistently oriented: the two triangles of an edge list it in opposite
//     directions;
//   * outward: the enclosed (signed) volume is positive; a mesh whose
//     triangles all face inward is reversed, and the report says so.
// Corners are matched exactly (the same coordinates in the file are the same
// vertex): STL stores every corner of every triangle, and exporters write a
// shared corner with the same digits.
// Every problem is reported with its count and the first place it occurs
// (triangle number, ASCII line, coordinates in the file's units).
#include <string>
#include <vector>

#include "geometry/triangle_mesh.hpp"

namespace mpsoil {

struct MeshIssue {
  std::string what;   // e.g. "edges used by only one triangle (holes in the surface)"
  std::size_t count = 0;
  std::string first;  // where the first one is
  // Fatal: no body can be made from the mesh. Open: fatal unless the body
  // allows an open mesh. Neither: reported only.
  enum class Severity { Note, Open, Fatal } severity = Severity::Note;
};

struct MeshCheck {
  TriangleMesh mesh;  // welded; reversed when it was inside out; collapsed triangles dropped
  std::vector<std::uint32_t> source;  // soup index of each mesh triangle
  std::size_t nonfinite = 0, collapsed = 0, zero_area = 0;
  std::size_t boundary_edges = 0, nonmanifold_edges = 0, misoriented_edges = 0;
  bool reversed = false;
  double volume = 0.0;  // enclosed volume in the file's units^3 (after any reversal)
  std::vector<MeshIssue> issues;

  bool closed() const { return boundary_edges == 0 && nonmanifold_edges == 0; }
};

MeshCheck check_mesh(const TriangleSoup& soup);

// Empty when a body can be built from the mesh; otherwise every blocking
// problem, with what can be done about it.
std::string unusable_reason(const MeshCheck& check, bool allow_open);

}  // namespace mpsoil
