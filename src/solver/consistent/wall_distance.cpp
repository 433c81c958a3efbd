#include "solver/consistent/wall_distance.hpp"

#include <algorithm>

#include "geometry/body_shape.hpp"
#include "geometry/mesh_shape.hpp"

namespace mpsoil {

WallDistance::WallDistance(std::span<const BodySpec> bodies, int dimension, double spacing,
                           double kernel_reach, const Domain& domain) {
  bodies_.resize(bodies.size());
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const BodySpec& body = bodies[b];
    if (body.role == BodyRole::Fluid) continue;
    // Faces a body has no surface at: open container faces and faces across
    // a periodic axis. The shape is stretched far through them.
    Vec3 lo = body.min, hi = body.max;
    double far = 0.0;
    for (int a = 0; a < dimension; ++a) far += 1e3 * (domain.period(a) + hi[a] - lo[a]);
    Entry e;
    if (body.shape == ShapeKind::Mesh) {
      // Exact up to a reach that covers a kernel radius beyond the wall's layers.
      const double reach = kernel_reach + (body.wall_layers + body.dummy_layers + 1) * spacing;
      e.shape = std::make_unique<MeshShape>(body.mesh->mesh, Lattice{.dimension = 3, .spacing = spacing},
                                            body.mesh->allow_open, reach);
    } else if (body.shape == ShapeKind::Box) {
      for (int a = 0; a < dimension; ++a) {
        if (domain.periodic[a]) lo[a] -= far, hi[a] += far;
        if (body.wall_form == WallForm::Container) {
          if (body.open_faces >> (2 * a) & 1u) lo[a] -= far;
          if (body.open_faces >> (2 * a + 1) & 1u) hi[a] += far;
        }
      }
      e.shape = std::make_unique<Box>(lo, hi, dimension);
    } else {
      e.shape = make_shape(body, dimension);
    }
    e.container = body.wall_form == WallForm::Container;
    bodies_[b] = std::move(e);
  }
}

double WallDistance::operator()(std::size_t body, const Vec3& x, const Vec3& offset) const {
  const Entry& e = bodies_[body];
  const Vec3 p = x - offset;
  const bool inside = e.shape->contains(p);
  const double d = inside ? e.shape->depth(p) : e.shape->outside_distance(p);
  if (e.container) return inside ? d : -d;
  return inside ? -d : d;
}

}  // namespace mpsoil
