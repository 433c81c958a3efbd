#include "geometry/body_shape.hpp"

#include <stdexcept>

namespace mpsoil {

std::unique_ptr<Shape> make_shape(const BodySpec& b, int dim) {
  switch (b.shape) {
    case ShapeKind::Box:
      return std::make_unique<Box>(b.min, b.max, dim);
    case ShapeKind::Cylinder:
      return std::make_unique<Cylinder>(b.center, b.axis, b.radius, b.height, dim);
    case ShapeKind::Sphere:
      return std::make_unique<Sphere>(b.center, b.radius, dim);
    case ShapeKind::Mesh:
      throw std::logic_error("make_shape: a mesh body is not a primitive shape");
  }
  return nullptr;
}

}  // namespace mpsoil
