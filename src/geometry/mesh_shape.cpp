#include "geometry/mesh_shape.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace mpsoil {

namespace {
Box bounds_of(const TriangleMesh& mesh) {
  Vec3 lo = mesh.vertices.at(0), hi = lo;
  for (const auto& v : mesh.vertices)
    for (std::size_t a = 0; a < 3; ++a) lo[a] = std::min(lo[a], v[a]), hi[a] = std::max(hi[a], v[a]);
  return Box(lo, hi, 3);
}
}  // namespace

MeshShape::MeshShape(const TriangleMesh& mesh, const Lattice& lattice, bool open_mesh, double reach)
    : Shape(3),
      parts_(std::make_shared<const Parts>(Parts{MeshInside(mesh, lattice, open_mesh), MeshDistance(mesh, reach),
                                                 bounds_of(mesh), mesh.triangles.size()})) {
  tolerance_ = parts_->bounds.tolerance();
}

std::string MeshShape::describe() const {
  const Box& b = parts_->bounds;
  return fmt::format("mesh({} triangles in [{}, {}] x [{}, {}] x [{}, {}])", parts_->triangles, b.lo()[0], b.hi()[0],
                     b.lo()[1], b.hi()[1], b.lo()[2], b.hi()[2]);
}

}  // namespace mpsoil
