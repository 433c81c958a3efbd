#pragma once
// The lattice across a nozzle exit: the points where an inlet's particles
// appear, one layer at a time. The same code serves 2-D (a line segment of
// width d) and 3-D (a disc of diameter d).
#include <vector>

#include "core/vec.hpp"

namespace mpsoil {

// Unit vectors across the exit, perpendicular to `direction` (unit) and to
// each other: one in 2-D (in the plane), two in 3-D. In 3-D the first is
// built from the coordinate axis least aligned with `direction`, so an
// axis-aligned nozzle gets an axis-aligned lattice.
std::vector<Vec3> exit_basis(const Vec3& direction, int dimension);

// The points of one layer, relative to the exit's centre: a square lattice
// of spacing l0 with m = max(1, round(d / l0)) points per transverse axis,
// centred on the exit, keeping the points within d/2 of the centre (in 2-D
// all m of them, so the layer is m l0 wide). Sorted as generated.
std::vector<Vec3> exit_offsets(const Vec3& direction, double diameter, double spacing, int dimension);

}  // namespace mpsoil
