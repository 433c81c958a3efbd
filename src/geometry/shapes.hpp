#pragma once
// Solid shapes from which bodies (fluid/soil specimens, plates, tanks) are
// built on the global lattice (geometry/lattice.hpp).
//
// One code path for 2-D and 3-D: every shape is constructed with the
// dimension of the scenario, and in 2-D the z coordinate of points and of the
// shape's parameters is ignored. 2-D rules:
//   * Box: the rectangle [lo.x, hi.x) × [lo.y, hi.y).
//   * Cylinder with its axis in the plane (axis 0 or 1): its axial section, a
//     rectangle of width 2·radius across the axis and length `height` along
//     it — so the 2-D UCT specimen is the plane-strain section of the 3-D one.
//   * Cylinder with axis 2 (z): the disk of `radius` around base_center.xy;
//     `height` is not used.
//   * Sphere: the disk of `radius` around center.xy.
//
// Boundary convention (shared with lattice.hpp): every shape is a half-open
// set, decided with a tolerance tol = kShapeTolerance·(size of the shape and
// of its coordinates) so that round-off never decides:
//   * along a box axis, along a cylinder's axis and across a 2-D cylinder
//     section: lo − tol ≤ p < hi − tol, i.e. a point on the lower face is
//     inside and one on the upper face is outside; adjacent boxes tile;
//   * radially (3-D cylinder, disks, spheres): inside iff r < radius − tol,
//     i.e. points on the rim are outside.
// Cell-centre lattice points never lie on faces at lattice half-steps, so for
// the usual aligned bodies the convention does not matter; it matters for
// cylinders, whose rim passes close to lattice points.
//
// depth(p), for p inside: distance from p to the shape's surface, used to
// number wall layers (layer = floor(depth/spacing)). Boxes: distance to the
// nearest face (so a box's layers are nested box shells); cylinders: the
// smaller of the radial and axial distances; spheres: radius − |p − c|.
// For points outside the result is ≤ 0 and has no further meaning.
//
// outside_distance(p), for p outside: an L∞-style gap, 0 inside. Boxes: the
// largest per-axis gap (so a tank's corners come out as full squares/cubes of
// layers); cylinders: the larger of the radial and axial gaps; spheres:
// |p − c| − radius.
#include <memory>
#include <string>

#include "core/vec.hpp"

namespace mpsoil {

// Relative size of the boundary tolerance (see above).
inline constexpr double kShapeTolerance = 1e-9;

class Box;

class Shape {
 public:
  virtual ~Shape() = default;

  int dimension() const { return dimension_; }
  // Absolute boundary tolerance of this shape [m].
  double tolerance() const { return tolerance_; }

  virtual bool contains(const Vec3& p) const = 0;
  virtual double depth(const Vec3& p) const = 0;
  virtual double outside_distance(const Vec3& p) const = 0;
  // Axis-aligned box holding the shape (z ignored in 2-D).
  virtual Box bounds() const = 0;
  virtual std::unique_ptr<Shape> clone() const = 0;
  // One line for logs and error messages, e.g. "cylinder(r=0.025, h=0.1, axis z)".
  virtual std::string describe() const = 0;

 protected:
  // Throws InputError unless dimension ∈ {2, 3}.
  explicit Shape(int dimension);
  Shape(const Shape&) = default;
  Shape& operator=(const Shape&) = default;

  int dimension_;
  double tolerance_ = 0.0;
};

// Axis-aligned box [lo, hi). Throws InputError unless lo < hi on every
// active axis.
class Box final : public Shape {
 public:
  Box(const Vec3& lo, const Vec3& hi, int dimension = 3);

  const Vec3& lo() const { return lo_; }
  const Vec3& hi() const { return hi_; }
  // hi − lo (z component 0 in 2-D).
  Vec3 extent() const;

  bool contains(const Vec3& p) const override;
  double depth(const Vec3& p) const override;
  double outside_distance(const Vec3& p) const override;
  Box bounds() const override { return *this; }
  std::unique_ptr<Shape> clone() const override { return std::make_unique<Box>(*this); }
  std::string describe() const override;

 private:
  Vec3 lo_, hi_;
};

// Circular cylinder: base disk centred at base_center, axis along coordinate
// axis `axis` (0 = x, 1 = y, 2 = z), extending from base_center[axis] to
// base_center[axis] + height. See the 2-D rules above. Throws InputError on a
// bad axis, radius ≤ 0, or height ≤ 0 where the height is used.
class Cylinder final : public Shape {
 public:
  Cylinder(const Vec3& base_center, int axis, double radius, double height, int dimension = 3);

  const Vec3& base_center() const { return base_center_; }
  int axis() const { return axis_; }
  double radius() const { return radius_; }
  double height() const { return height_; }
  // True in 2-D with axis 2: the shape is a disk and `height` is unused.
  bool is_disk() const { return dimension_ == 2 && axis_ == 2; }

  bool contains(const Vec3& p) const override;
  double depth(const Vec3& p) const override;
  double outside_distance(const Vec3& p) const override;
  Box bounds() const override;
  std::unique_ptr<Shape> clone() const override { return std::make_unique<Cylinder>(*this); }
  std::string describe() const override;

 private:
  // Squared distance from the axis in 3-D / across the axis in a 2-D section.
  double radial_sq(const Vec3& p) const;
  double axial(const Vec3& p) const { return p[axis_index()] - base_center_[axis_index()]; }
  std::size_t axis_index() const { return static_cast<std::size_t>(axis_); }

  Vec3 base_center_;
  int axis_;
  double radius_, height_;
};

// Ball of `radius` around `center` (a disk in 2-D). Throws InputError unless
// radius > 0.
class Sphere final : public Shape {
 public:
  Sphere(const Vec3& center, double radius, int dimension = 3);

  const Vec3& center() const { return center_; }
  double radius() const { return radius_; }

  bool contains(const Vec3& p) const override;
  double depth(const Vec3& p) const override;
  double outside_distance(const Vec3& p) const override;
  Box bounds() const override;
  std::unique_ptr<Shape> clone() const override { return std::make_unique<Sphere>(*this); }
  std::string describe() const override;

 private:
  double distance(const Vec3& p) const;

  Vec3 center_;
  double radius_;
};

}  // namespace mpsoil
