#pragma once
// A body of a scenario after loading (SI units): its shape, its role (fluid,
// fixed or moving wall) and how its walls are built. Geometry, set-up and
// the solver schemes read it; the loader (scenario/loader.cpp) makes it.
#include <memory>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/vec.hpp"
#include "geometry/mesh_import.hpp"

namespace mpsoil {

enum class ShapeKind { Box, Cylinder, Sphere, Mesh };
enum class BodyRole { Fluid, FixedWall, MovingWall };
enum class WallForm { Solid, Container };

const char* to_string(ShapeKind k);
const char* to_string(BodyRole r);

// One row of a body's velocity table: from `time` on the velocity moves
// linearly towards the next row's.
struct VelocityKnot {
  double time = 0.0;  // [s]
  Vec3 velocity{};    // [m/s]
};

struct BodySpec {
  std::string name;
  ShapeKind shape = ShapeKind::Box;
  BodyRole role = BodyRole::Fluid;
  std::size_t material = 0;  // index into the scenario's materials
  // Box: lower and upper corner.
  Vec3 min{}, max{};
  // Cylinder: centre of the base, axis (0 = x, 1 = y, 2 = z), radius, height.
  // Sphere: centre and radius.
  Vec3 center{};
  int axis = 2;
  double radius = 0.0;
  double height = 0.0;
  // Mesh: the STL file as given and resolved against the scenario file's
  // folder, its placement, and the mesh itself — read, checked and placed at
  // load, shared by copies of the scenario.
  std::string mesh_file_given;
  MeshTransform mesh_transform;
  std::shared_ptr<const ImportedMesh> mesh;
  // Walls: solid body, or a container around the box (walls outside it).
  WallForm wall_form = WallForm::Solid;
  unsigned open_faces = 0;  // container faces left open: bit 2*axis (-), 2*axis+1 (+)
  int wall_layers = 2;
  int dummy_layers = 2;
  bool free_slip = false;  // walls: no tangential stress on the fluid
  Vec3 velocity{};         // initial velocity (fluid) or prescribed constant velocity (moving wall)
  // Moving walls: a prescribed velocity in time instead of the constant one,
  // times strictly increasing (see simulation/body_motion.hpp). Empty: use `velocity`.
  std::vector<VelocityKnot> motion;
  SourceLocation where;
};

}  // namespace mpsoil
