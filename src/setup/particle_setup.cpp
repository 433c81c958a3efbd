#include "setup/particle_setup.hpp"

#include "geometry/body_builder.hpp"
#include "geometry/lattice.hpp"

namespace mpsoil {

std::unique_ptr<Shape> make_shape(const BodySpec& b, int dim) {
  switch (b.shape) {
    case ShapeKind::Box: return std::make_unique<Box>(b.min, b.max, dim);
    case ShapeKind::Cylinder: return std::make_unique<Cylinder>(b.center, b.axis, b.radius, b.height, dim);
    case ShapeKind::Sphere: return std::make_unique<Sphere>(b.center, b.radius, dim);
  }
  return nullptr;
}

ParticleSetup build_particles(const Scenario& sc) {
  ParticleSetup setup{ParticleSet(sc.dimension), {}, 0};
  const Lattice lattice{.dimension = sc.dimension, .spacing = sc.spacing};
  setup.bodies.resize(sc.bodies.size());
  std::vector<std::unique_ptr<Shape>> solids;

  for (std::size_t bi = 0; bi < sc.bodies.size(); ++bi) {
    const BodySpec& b = sc.bodies[bi];
    setup.bodies[bi].name = b.name;
    if (b.role == BodyRole::Fluid) continue;
    const auto mat = static_cast<std::uint16_t>(b.material);
    const auto body = static_cast<std::uint16_t>(bi);
    WallCounts c;
    if (b.wall_form == WallForm::Container) {
      const Box interior(b.min, b.max, sc.dimension);
      c = add_container_wall(setup.particles, interior, b.open_faces, lattice, b.wall_layers, b.dummy_layers, mat, body);
    } else {
      auto shape = make_shape(b, sc.dimension);
      c = add_solid_wall(setup.particles, *shape, lattice, b.wall_layers, b.dummy_layers, mat, body);
      solids.push_back(std::move(shape));
    }
    setup.bodies[bi].wall = c.wall;
    setup.bodies[bi].dummy = c.dummy;
  }
  for (std::size_t bi = 0; bi < sc.bodies.size(); ++bi) {
    const BodySpec& b = sc.bodies[bi];
    if (b.role != BodyRole::Fluid) continue;
    const std::size_t first = setup.particles.size();
    fill_shape(setup.particles, *make_shape(b, sc.dimension), lattice, ParticleRole::Fluid,
               static_cast<std::uint16_t>(b.material), static_cast<std::uint16_t>(bi));
    for (std::size_t i = first; i < setup.particles.size(); ++i) {
      setup.particles.vx[i] = b.velocity[0];
      setup.particles.vy[i] = b.velocity[1];
      setup.particles.vz[i] = b.velocity[2];
    }
  }
  for (const auto& s : solids) setup.removed_overlaps += remove_fluid_inside(setup.particles, *s);
  for (std::size_t i = 0; i < setup.particles.size(); ++i)
    if (setup.particles.role[i] == ParticleRole::Fluid) ++setup.bodies[setup.particles.body[i]].fluid;
  return setup;
}

}  // namespace mpsoil
