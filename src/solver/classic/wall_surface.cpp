#include "solver/classic/wall_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "geometry/body_shape.hpp"
#include "geometry/mesh_shape.hpp"
#include "geometry/shapes.hpp"

namespace mpsoil {

namespace {

// A container particle lies outside the inside box: the surface point is
// the box's closest point (a corner particle faces the corner diagonally).
WallSurfacePoint container_point(const BodySpec& b, const Vec3& p, int dim) {
  Vec3 to_surface{0, 0, 0};
  for (int a = 0; a < dim; ++a) to_surface[a] = std::clamp(p[a], b.min[a], b.max[a]) - p[a];
  const double d = norm(to_surface);
  if (d == 0.0) return {};
  return {d, (1.0 / d) * to_surface};
}

// Inside a solid shape: depth from the shape, normal = -grad(depth) by
// central differences (exact for the planar faces; an average where two
// faces are equally near).
WallSurfacePoint solid_point(const Shape& shape, const Vec3& p, int dim, double l0) {
  const double h = 1e-3 * l0;
  Vec3 g{0, 0, 0};
  for (int a = 0; a < dim; ++a) {
    Vec3 lo = p, hi = p;
    lo[a] -= h;
    hi[a] += h;
    g[a] = (shape.depth(hi) - shape.depth(lo)) / (2.0 * h);
  }
  const double gn = norm(g);
  if (gn == 0.0) return {};
  return {shape.depth(p), (-1.0 / gn) * g};
}

}  // namespace

std::vector<WallSurfacePoint> wall_surface_points(std::span<const BodySpec> bodies, int dim, double spacing,
                                                  const Domain& domain, const ParticleSet& ps) {
  std::vector<std::unique_ptr<Shape>> solids(bodies.size());
  for (std::size_t bi = 0; bi < bodies.size(); ++bi) {
    const BodySpec& b = bodies[bi];
    if (b.role == BodyRole::Fluid || b.wall_form == WallForm::Container) continue;
    if (b.shape == ShapeKind::Box) {
      // As the builder does: no faces across a periodic axis.
      Vec3 lo = b.min, hi = b.max;
      for (int a = 0; a < dim; ++a)
        if (domain.periodic[a]) {
          const double far = 1e3 * domain.period(a);
          lo[a] -= far;
          hi[a] += far;
        }
      solids[bi] = std::make_unique<Box>(lo, hi, dim);
    } else if (b.shape == ShapeKind::Mesh) {
      // Depth is exact up to the deepest layer (and the difference step past it).
      const double reach = (b.wall_layers + b.dummy_layers + 1) * spacing;
      solids[bi] = std::make_unique<MeshShape>(b.mesh->mesh, Lattice{.dimension = 3, .spacing = spacing},
                                               b.mesh->allow_open, reach);
    } else {
      solids[bi] = make_shape(b, dim);
    }
  }
  std::vector<WallSurfacePoint> out(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.role[i] == ParticleRole::Fluid) continue;
    const BodySpec& b = bodies[ps.body[i]];
    const Vec3 p = ps.position(i);
    out[ps.id[i]] = b.wall_form == WallForm::Container ? container_point(b, p, dim)
                                                       : solid_point(*solids[ps.body[i]], p, dim, spacing);
  }
  return out;
}

}  // namespace mpsoil
