#include "solver/classic/wall_patches.hpp"

#include <cmath>
#include <memory>

#include "geometry/mesh_distance.hpp"
#include "geometry/mesh_patches.hpp"

namespace mpsoil {

namespace {

// Faces of a solid box within one spacing of p (the first layer).
Vec3 solid_box(const BodySpec& b, const Vec3& p, int dim, double l0, double area) {
  Vec3 an{0, 0, 0};
  for (int a = 0; a < dim; ++a) {
    if (p[a] - b.min[a] < l0) an[a] -= area;
    if (b.max[a] - p[a] < l0) an[a] += area;
  }
  return an;
}

// A container wall particle faces the inside across exactly one face:
// outside the box along one axis by less than a spacing, and inside the
// face's extent along the others. Corner particles face no face.
Vec3 container(const BodySpec& b, const Vec3& p, int dim, double l0, double area) {
  Vec3 an{0, 0, 0};
  int outside_axes = 0, axis = -1;
  bool low = false;
  for (int a = 0; a < dim; ++a) {
    if (p[a] < b.min[a]) {
      ++outside_axes;
      axis = a;
      low = true;
    } else if (p[a] > b.max[a]) {
      ++outside_axes;
      axis = a;
      low = false;
    }
  }
  if (outside_axes != 1) return an;
  const double gap = low ? b.min[axis] - p[axis] : p[axis] - b.max[axis];
  const unsigned face = 1u << (2 * axis + (low ? 0 : 1));
  if (gap < l0 && !(b.open_faces & face)) an[axis] = low ? area : -area;  // into the inside
  return an;
}

Vec3 cylinder(const BodySpec& b, const Vec3& p, int dim, double l0, double area) {
  Vec3 an{0, 0, 0};
  const int ax = b.axis;
  if (!(dim == 2 && ax == 2)) {  // a 2-D cylinder along z is a disk: no end faces
    const double s = p[ax] - b.center[ax];
    if (s < l0) an[ax] -= area;
    if (b.height - s < l0) an[ax] += area;
  }
  Vec3 radial = p - b.center;
  radial[ax] = 0.0;
  if (dim == 2) radial[2] = 0.0;
  const double r = norm(radial);
  if (r > 0 && b.radius - r < l0) an = an + (area / r) * radial;
  return an;
}

Vec3 sphere(const BodySpec& b, const Vec3& p, double l0, double area) {
  const Vec3 d = p - b.center;
  const double r = norm(d);
  return (r > 0 && b.radius - r < l0) ? (area / r) * d : Vec3{0, 0, 0};
}

}  // namespace

std::vector<Vec3> wall_patches(std::span<const BodySpec> bodies, int dimension, double spacing,
                               const ParticleSet& ps) {
  const double l0 = spacing;
  const double area = dimension == 3 ? l0 * l0 : l0;
  std::vector<Vec3> out(ps.size(), Vec3{0, 0, 0});
  // Mesh walls: a triangle grid per body, built once.
  std::vector<std::unique_ptr<MeshDistance>> near(bodies.size());
  for (std::size_t b = 0; b < bodies.size(); ++b)
    if (bodies[b].shape == ShapeKind::Mesh && bodies[b].role != BodyRole::Fluid)
      near[b] = std::make_unique<MeshDistance>(bodies[b].mesh->mesh, l0);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.role[i] != ParticleRole::Wall) continue;
    const BodySpec& b = bodies[ps.body[i]];
    const Vec3 p = ps.position(i);
    Vec3 an{0, 0, 0};
    if (b.shape == ShapeKind::Mesh) {
      an = mesh_wall_patch(b.mesh->mesh, *near[ps.body[i]], p, l0, area);
    } else if (b.wall_form == WallForm::Container) {
      an = container(b, p, dimension, l0, area);
    } else if (b.shape == ShapeKind::Box) {
      an = solid_box(b, p, dimension, l0, area);
    } else if (b.shape == ShapeKind::Cylinder) {
      an = cylinder(b, p, dimension, l0, area);
    } else if (b.shape == ShapeKind::Sphere) {
      an = sphere(b, p, l0, area);
    }
    out[ps.id[i]] = an;
  }
  return out;
}

}  // namespace mpsoil
