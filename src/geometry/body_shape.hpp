#pragma once
// The primitive shape of a box, cylinder or sphere body (not of a mesh body:
// those are built by geometry/mesh_bodies.hpp).
#include <memory>

#include "geometry/body_spec.hpp"
#include "geometry/shapes.hpp"

namespace mpsoil {

std::unique_ptr<Shape> make_shape(const BodySpec& body, int dimension);

}  // namespace mpsoil
