#pragma once
// A triangle mesh seen through the Shape interface (geometry/shapes.hpp), for
// code that asks single points about a body: contains (the exact rule of
// geometry/mesh_inside.hpp), depth inside and distance outside (to the
// nearest triangle, geometry/mesh_distance.hpp). Distances are exact up to
// `reach` and reported as `reach` beyond it. Bodies are built with
// geometry/mesh_bodies.hpp, which treats whole lattices at once.
#include <memory>
#include <string>

#include "geometry/lattice.hpp"
#include "geometry/mesh_distance.hpp"
#include "geometry/mesh_inside.hpp"
#include "geometry/shapes.hpp"
#include "geometry/triangle_mesh.hpp"

namespace mpsoil {

class MeshShape final : public Shape {
 public:
  // `mesh` must outlive the shape and its clones. 3-D lattices only.
  MeshShape(const TriangleMesh& mesh, const Lattice& lattice, bool open_mesh, double reach);

  bool contains(const Vec3& p) const override { return parts_->inside.contains(p); }
  double depth(const Vec3& p) const override { return parts_->distance.distance(p); }
  double outside_distance(const Vec3& p) const override { return contains(p) ? 0.0 : parts_->distance.distance(p); }
  Box bounds() const override { return parts_->bounds; }
  std::unique_ptr<Shape> clone() const override { return std::make_unique<MeshShape>(*this); }
  std::string describe() const override;

 private:
  struct Parts {
    MeshInside inside;
    MeshDistance distance;
    Box bounds;
    std::size_t triangles;
  };
  std::shared_ptr<const Parts> parts_;  // shared by clones
};

}  // namespace mpsoil
