#pragma once
// Signed distance from a point to the surface of a rigid body's material,
// positive on the fluid side: what the consistent scheme needs to give a
// wall particle the velocity that continues the fluid's linear profile
// through the wall surface (Morris, Fox & Zhu 1997), so that a fluid
// particle's gradient sees the wall surface, not the wall particles, as
// where the wall velocity holds.
#include <memory>
#include <span>
#include <vector>

#include "core/vec.hpp"
#include "geometry/body_spec.hpp"
#include "geometry/shapes.hpp"
#include "neighbors/domain.hpp"

namespace mpsoil {

class WallDistance {
 public:
  // reach: the largest kernel radius [m], how far beyond its layers a
  // mesh wall's distance must be exact.
  WallDistance(std::span<const BodySpec> bodies, int dimension, double spacing, double reach,
               const Domain& domain);
  // Distance of x from body b's surface, with the body displaced by
  // `offset` from its initial position; > 0 outside the wall material.
  double operator()(std::size_t body, const Vec3& x, const Vec3& offset) const;

 private:
  struct Entry {
    std::unique_ptr<Shape> shape;  // solid: the material; container: the (opened) interior
    bool container = false;
  };
  std::vector<Entry> bodies_;
};

}  // namespace mpsoil
