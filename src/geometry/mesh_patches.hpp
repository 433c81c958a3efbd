#pragma once
// The wall surface a particle of a mesh wall stands for (the mesh
// counterpart of the primitive rules in solver/classic/wall_patches.hpp): `area`
// times the sum, over the faces within one spacing of the particle, of each
// face's outward unit normal. A face is a group of nearby triangles whose
// normals lie within 45° of each other (the facets of a curved surface are
// one face; the sides of a box corner are separate faces), so a mesh of a
// box gives the vectors of the Box rule.
#include <vector>

#include "geometry/mesh_distance.hpp"
#include "geometry/triangle_mesh.hpp"

namespace mpsoil {

// `near` must have been built on `mesh` with a reach of at least `spacing`.
Vec3 mesh_wall_patch(const TriangleMesh& mesh, const MeshDistance& near, const Vec3& p, double spacing, double area);

}  // namespace mpsoil
