#include "setup/particle_setup.hpp"

#include "geometry/body_builder.hpp"
#include "geometry/lattice.hpp"
#include "geometry/mesh_bodies.hpp"

#include <algorithm>
#include <stdexcept>

namespace mpsoil {

std::unique_ptr<Shape> make_shape(const BodySpec& b, int dim) {
  switch (b.shape) {
    case ShapeKind::Box: return std::make_unique<Box>(b.min, b.max, dim);
    case ShapeKind::Cylinder: return std::make_unique<Cylinder>(b.center, b.axis, b.radius, b.height, dim);
    case ShapeKind::Sphere: return std::make_unique<Sphere>(b.center, b.radius, dim);
    case ShapeKind::Mesh: throw std::logic_error("make_shape: a mesh body is not a primitive shape");
  }
  return nullptr;
}

namespace {
// A wall box that spans a periodic axis has no faces across it: its layers
// are numbered as if the box went on through the period, then the particles
// outside the box along that axis are dropped (the period wraps them in).
WallCounts add_periodic_box_wall(ParticleSet& ps, const Scenario& sc, const BodySpec& b, const Lattice& lattice,
                                 std::uint16_t mat, std::uint16_t body) {
  Vec3 lo = b.min, hi = b.max;
  const double pad = (b.wall_layers + b.dummy_layers + 1) * sc.spacing;
  for (int a = 0; a < sc.dimension; ++a)
    if (sc.domain.periodic[a]) {
      lo[a] -= pad;
      hi[a] += pad;
    }
  const std::size_t first = ps.size();
  add_solid_wall(ps, Box(lo, hi, sc.dimension), lattice, b.wall_layers, b.dummy_layers, mat, body);
  std::vector<unsigned char> drop(ps.size(), 0);
  WallCounts c;
  for (std::size_t i = first; i < ps.size(); ++i) {
    const double p[3] = {ps.x[i], ps.y[i], ps.z[i]};
    for (int a = 0; a < sc.dimension; ++a)
      if (sc.domain.periodic[a] && (p[a] < b.min[a] || p[a] >= b.max[a])) drop[i] = 1;
    if (!drop[i]) (ps.role[i] == ParticleRole::Wall ? c.wall : c.dummy)++;
  }
  ps.erase_flagged(drop);
  ps.renumber_ids();
  return c;
}
}  // namespace

ParticleSetup build_particles(const Scenario& sc) {
  ParticleSetup setup{ParticleSet(sc.dimension), {}, 0};
  const Lattice lattice{.dimension = sc.dimension, .spacing = sc.spacing};
  setup.bodies.resize(sc.bodies.size());
  // Solid walls, which remove the fluid particles inside them: a primitive shape or a mesh.
  struct Solid {
    std::size_t body;
    std::unique_ptr<Shape> shape;
    const ImportedMesh* mesh = nullptr;
  };
  std::vector<Solid> solids;

  for (std::size_t bi = 0; bi < sc.bodies.size(); ++bi) {
    const BodySpec& b = sc.bodies[bi];
    setup.bodies[bi].name = b.name;
    if (b.role == BodyRole::Fluid) continue;
    const auto mat = static_cast<std::uint16_t>(b.material);
    const auto body = static_cast<std::uint16_t>(bi);
    WallCounts c;
    if (b.shape == ShapeKind::Mesh) {
      c = add_mesh_wall(setup.particles, b.mesh->mesh, b.mesh->allow_open, lattice, b.wall_layers, b.dummy_layers,
                        mat, body);
      solids.push_back({bi, nullptr, b.mesh.get()});
    } else if (b.wall_form == WallForm::Container) {
      const Box interior(b.min, b.max, sc.dimension);
      c = add_container_wall(setup.particles, interior, b.open_faces, lattice, b.wall_layers, b.dummy_layers, mat, body);
    } else {
      auto shape = make_shape(b, sc.dimension);
      if (b.shape == ShapeKind::Box && std::any_of(sc.domain.periodic.begin(), sc.domain.periodic.end(), [](bool p) { return p; })) {
        c = add_periodic_box_wall(setup.particles, sc, b, lattice, mat, body);
      } else {
        c = add_solid_wall(setup.particles, *shape, lattice, b.wall_layers, b.dummy_layers, mat, body);
      }
      solids.push_back({bi, std::move(shape), nullptr});
    }
    setup.bodies[bi].wall = c.wall;
    setup.bodies[bi].dummy = c.dummy;
  }
  for (std::size_t bi = 0; bi < sc.bodies.size(); ++bi) {
    const BodySpec& b = sc.bodies[bi];
    if (b.role != BodyRole::Fluid) continue;
    const std::size_t first = setup.particles.size();
    const auto mat = static_cast<std::uint16_t>(b.material);
    const auto body = static_cast<std::uint16_t>(bi);
    if (b.shape == ShapeKind::Mesh)
      fill_mesh(setup.particles, b.mesh->mesh, b.mesh->allow_open, lattice, ParticleRole::Fluid, mat, body);
    else
      fill_shape(setup.particles, *make_shape(b, sc.dimension), lattice, ParticleRole::Fluid, mat, body);
    for (std::size_t i = first; i < setup.particles.size(); ++i) {
      setup.particles.vx[i] = b.velocity[0];
      setup.particles.vy[i] = b.velocity[1];
      setup.particles.vz[i] = b.velocity[2];
    }
  }
  for (const auto& s : solids) {
    const std::size_t removed = s.mesh ? remove_fluid_inside(setup.particles, s.mesh->mesh, s.mesh->allow_open, lattice)
                                       : remove_fluid_inside(setup.particles, *s.shape);
    setup.bodies[s.body].removed_fluid += removed;
    setup.removed_overlaps += removed;
  }
  for (std::size_t i = 0; i < setup.particles.size(); ++i)
    if (setup.particles.role[i] == ParticleRole::Fluid) ++setup.bodies[setup.particles.body[i]].fluid;
  return setup;
}

}  // namespace mpsoil
