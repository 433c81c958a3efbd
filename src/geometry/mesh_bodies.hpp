#pragma once
// Bodies from triangle meshes (CAD import), on the global lattice — the mesh
// counterparts of fill_shape, add_solid_wall and remove_fluid_inside in
// geometry/body_builder.hpp, with the same conventions: points appended in
// lattice order (x fastest, then y, then z), layers numbered by depth below
// the surface (geometry/wall_layers.hpp), 3-D only.
//
// Inside means the exact winding-number test of geometry/mesh_inside.hpp;
// depth is the distance to the nearest triangle (geometry/mesh_distance.hpp).
// `open_mesh` selects the six-ray rule of mesh_inside.hpp for meshes with
// holes. The mesh is expected outward-oriented (geometry/mesh_check.hpp).
#include <cstdint>

#include "geometry/body_builder.hpp"
#include "geometry/lattice.hpp"
#include "geometry/triangle_mesh.hpp"
#include "particles/particle_set.hpp"

namespace mpsoil {

// Lattice block that holds every point of the mesh (its bounds widened by one spacing).
LatticeBlock mesh_block(const TriangleMesh& mesh, const Lattice& lattice);

// Appends a particle of `role` at every lattice point inside the mesh; returns how many.
std::size_t fill_mesh(ParticleSet& particles, const TriangleMesh& mesh, bool open_mesh, const Lattice& lattice,
                      ParticleRole role, std::uint16_t material, std::uint16_t body);

// A solid wall body: the lattice points inside the mesh within wall_layers +
// dummy_layers layers of its surface.
WallCounts add_mesh_wall(ParticleSet& particles, const TriangleMesh& mesh, bool open_mesh, const Lattice& lattice,
                         int wall_layers, int dummy_layers, std::uint16_t material, std::uint16_t body);

// Removes the Fluid particles inside the mesh; returns the number removed
// (ids renumbered as in remove_fluid_inside of body_builder.hpp). Particles
// on lattice points use the lattice test; any other particle is tested on
// its own, with the same rule.
std::size_t remove_fluid_inside(ParticleSet& particles, const TriangleMesh& mesh, bool open_mesh,
                                const Lattice& lattice);

}  // namespace mpsoil
