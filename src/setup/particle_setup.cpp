#include "setup/particle_setup.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>

#include "core/error.hpp"
#include "core/printable.hpp"
#include "geometry/body_builder.hpp"
#include "geometry/body_shape.hpp"
#include "geometry/lattice.hpp"
#include "geometry/mesh_bodies.hpp"

namespace mpsoil {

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
// Fluid bodies fill the one global lattice, so two that overlap put two
// particles on the same lattice points: the pressure solve would fail a few
// dozen steps later, blaming itself.
void refuse_overlapping_fluids(const Scenario& sc, const ParticleSet& ps) {
  const double inv = 1.0 / sc.spacing;
  std::vector<std::pair<std::array<std::int64_t, 3>, std::uint16_t>> points;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.role[i] == ParticleRole::Fluid)
      points.push_back({{std::llround(ps.x[i] * inv - 0.5), std::llround(ps.y[i] * inv - 0.5),
                         std::llround(ps.z[i] * inv - 0.5)},
                        ps.body[i]});
  std::sort(points.begin(), points.end());
  std::map<std::pair<std::uint16_t, std::uint16_t>, std::size_t> shared;
  for (std::size_t k = 1; k < points.size(); ++k)
    if (points[k].first == points[k - 1].first && points[k].second != points[k - 1].second)
      ++shared[{points[k - 1].second, points[k].second}];
  if (shared.empty()) return;
  const auto& [bodies, count] = *shared.begin();
  const BodySpec& a = sc.bodies[bodies.first];
  const BodySpec& b = sc.bodies[bodies.second];
  throw InputError(
      b.where,
      fmt::format("fluid bodies '{}' and '{}' overlap: {} lattice points would hold a particle of "
                  "each ({} is the other body). Fluid bodies must not overlap; move or shrink one of "
                  "them (boxes that only touch, max of one = min of the other, are fine)",
                  printable(a.name), printable(b.name), count, a.where.str()));
}

std::string extent_text(const BodySpec& b, const Scenario& sc) {
  const auto shape = b.shape == ShapeKind::Mesh ? nullptr : make_shape(b, sc.dimension);
  const Vec3 lo = shape ? shape->bounds().lo() : b.mesh->lo;
  const Vec3 hi = shape ? shape->bounds().hi() : b.mesh->hi;
  std::vector<std::string> parts;
  for (int a = 0; a < sc.dimension; ++a) parts.push_back(fmt::format("{:.3g}", hi[a] - lo[a]));
  return fmt::format("{} m", fmt::join(parts, " x "));
}

// A body without a particle is a mistake: a mesh in metres read as
// millimetres, a body smaller than one particle, a fluid wholly inside a wall.
void refuse_empty_bodies(const Scenario& sc, const ParticleSetup& setup) {
  for (std::size_t bi = 0; bi < sc.bodies.size(); ++bi) {
    const BodySpec& b = sc.bodies[bi];
    const BodyParticleCounts& c = setup.bodies[bi];
    if (c.total() > 0) continue;
    std::string why =
        fmt::format("it spans {}, against a particle spacing of {:g} m", extent_text(b, sc), sc.spacing);
    if (b.shape == ShapeKind::Mesh)
      why += fmt::format(
          "; its mesh is read with unit = {:g} m per file unit: if the file is in other units, set "
          "`unit` to match (\"m\", \"mm\", ...)",
          b.mesh_transform.unit);
    if (b.role == BodyRole::Fluid && c.removed_fluid == 0 && setup.removed_overlaps > 0)
      why += "; or it lies wholly inside a solid wall, which removes the fluid inside it";
    throw InputError(b.where,
                     fmt::format("body '{}' makes no particle: {}. Make the body larger than the spacing "
                                 "or the spacing smaller",
                                 printable(b.name), why));
  }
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
  refuse_overlapping_fluids(sc, setup.particles);
  refuse_empty_bodies(sc, setup);
  return setup;
}

}  // namespace mpsoil
