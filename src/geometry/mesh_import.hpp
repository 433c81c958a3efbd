#pragma once
// CAD import of one body: reads an STL file (geometry/stl_reader.hpp), checks
// it (geometry/mesh_check.hpp) and places it in the scenario: file units to
// metres, scale, rotation, translation. Refuses a mesh no body can be made
// from (InputError naming the file, each problem with its count and first
// place, and the option that would let it through where there is one).
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/mesh_check.hpp"
#include "geometry/triangle_mesh.hpp"

namespace mpsoil {

// p_scenario = translation + R · (unit · scale · p_file), R = Rz · Ry · Rx:
// rotations about the fixed x, then y, then z axes through the file's origin.
struct MeshTransform {
  double unit = 1.0;   // metres per file unit (STL files carry no unit)
  double scale = 1.0;  // > 0
  Vec3 rotation_deg{0.0, 0.0, 0.0};
  Vec3 translation{0.0, 0.0, 0.0};  // [m]

  Vec3 apply(const Vec3& p) const;
};

struct ImportedMesh {
  std::filesystem::path file;
  bool binary = false;
  std::size_t file_triangles = 0;  // as read, before degenerate ones are dropped
  MeshCheck check;                 // its `mesh` is moved into `mesh` below
  TriangleMesh mesh;               // in the scenario [m], outward
  Vec3 lo{}, hi{};                 // bounding box in the scenario [m]
  bool allow_open = false;

  // What was read and found, for `mpsoil check` and the run log: format,
  // counts, closed/oriented state, every reported issue, and the bounding
  // box in metres (a unit mix-up shows at once).
  std::vector<std::string> report() const;
};

ImportedMesh import_mesh(const std::filesystem::path& file, const MeshTransform& transform, bool allow_open);

}  // namespace mpsoil
