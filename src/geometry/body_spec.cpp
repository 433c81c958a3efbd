#include "geometry/body_spec.hpp"

namespace mpsoil {

const char* to_string(ShapeKind k) {
  switch (k) {
    case ShapeKind::Box:
      return "box";
    case ShapeKind::Cylinder:
      return "cylinder";
    case ShapeKind::Sphere:
      return "sphere";
    case ShapeKind::Mesh:
      return "mesh";
  }
  return "?";
}

const char* to_string(BodyRole r) {
  switch (r) {
    case BodyRole::Fluid:
      return "fluid";
    case BodyRole::FixedWall:
      return "fixed_wall";
    case BodyRole::MovingWall:
      return "moving_wall";
  }
  return "?";
}

}  // namespace mpsoil
