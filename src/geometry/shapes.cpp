#include "geometry/shapes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace mpsoil {

namespace {

constexpr const char* kAxisName[3] = {"x", "y", "z"};

bool finite(const Vec3& v, int dimension) {
  for (int a = 0; a < dimension; ++a)
    if (!std::isfinite(v[static_cast<std::size_t>(a)])) return false;
  return true;
}

// Largest |coordinate| of v over the active axes.
double max_abs(const Vec3& v, int dimension) {
  double m = 0.0;
  for (int a = 0; a < dimension; ++a) m = std::max(m, std::abs(v[static_cast<std::size_t>(a)]));
  return m;
}

// Half-open membership lo − tol ≤ x < hi − tol.
bool in_half_open(double x, double lo, double hi, double tol) { return x >= lo - tol && x < hi - tol; }

}  // namespace

Shape::Shape(int dimension) : dimension_(dimension) {
  if (dimension != 2 && dimension != 3)
    throw InputError(fmt::format("shape: dimension must be 2 or 3, got {}", dimension));
}

// ---------------------------------------------------------------- Box

Box::Box(const Vec3& lo, const Vec3& hi, int dimension) : Shape(dimension), lo_(lo), hi_(hi) {
  if (!finite(lo, dimension) || !finite(hi, dimension)) throw InputError("box: corners must be finite");
  for (int a = 0; a < dimension; ++a) {
    const auto s = static_cast<std::size_t>(a);
    if (!(lo[s] < hi[s]))
      throw InputError(fmt::format("box: lo.{0} = {1} must be smaller than hi.{0} = {2}", kAxisName[a], lo[s], hi[s]));
  }
  if (dimension == 2) lo_[2] = hi_[2] = 0.0;
  double scale = std::max(max_abs(lo_, dimension), max_abs(hi_, dimension));
  for (int a = 0; a < dimension; ++a) scale = std::max(scale, hi_[static_cast<std::size_t>(a)] - lo_[static_cast<std::size_t>(a)]);
  tolerance_ = kShapeTolerance * scale;
}

Vec3 Box::extent() const { return hi_ - lo_; }

bool Box::contains(const Vec3& p) const {
  for (int a = 0; a < dimension_; ++a) {
    const auto s = static_cast<std::size_t>(a);
    if (!in_half_open(p[s], lo_[s], hi_[s], tolerance_)) return false;
  }
  return true;
}

double Box::depth(const Vec3& p) const {
  double d = std::numeric_limits<double>::infinity();
  for (int a = 0; a < dimension_; ++a) {
    const auto s = static_cast<std::size_t>(a);
    d = std::min({d, p[s] - lo_[s], hi_[s] - p[s]});
  }
  return d;
}

double Box::outside_distance(const Vec3& p) const {
  double d = 0.0;
  for (int a = 0; a < dimension_; ++a) {
    const auto s = static_cast<std::size_t>(a);
    d = std::max({d, lo_[s] - p[s], p[s] - hi_[s]});
  }
  return d;
}

std::string Box::describe() const {
  if (dimension_ == 2) return fmt::format("box([{}, {}] x [{}, {}])", lo_[0], hi_[0], lo_[1], hi_[1]);
  return fmt::format("box([{}, {}] x [{}, {}] x [{}, {}])", lo_[0], hi_[0], lo_[1], hi_[1], lo_[2], hi_[2]);
}

// ---------------------------------------------------------------- Cylinder

Cylinder::Cylinder(const Vec3& base_center, int axis, double radius, double height, int dimension)
    : Shape(dimension), base_center_(base_center), axis_(axis), radius_(radius), height_(height) {
  if (axis < 0 || axis > 2) throw InputError(fmt::format("cylinder: axis must be 0, 1 or 2 (x, y, z), got {}", axis));
  if (!finite(base_center, dimension)) throw InputError("cylinder: base centre must be finite");
  if (!std::isfinite(radius) || radius <= 0.0)
    throw InputError(fmt::format("cylinder: radius must be positive, got {}", radius));
  if (!is_disk() && (!std::isfinite(height) || height <= 0.0))
    throw InputError(fmt::format("cylinder: height must be positive, got {}", height));
  if (dimension == 2) base_center_[2] = 0.0;
  double scale = std::max(max_abs(base_center_, dimension), 2.0 * radius);
  if (!is_disk()) scale = std::max({scale, height, std::abs(base_center_[axis_index()] + height)});
  tolerance_ = kShapeTolerance * scale;
}

double Cylinder::radial_sq(const Vec3& p) const {
  double r2 = 0.0;
  for (int a = 0; a < dimension_; ++a) {
    if (a == axis_) continue;
    const auto s = static_cast<std::size_t>(a);
    const double d = p[s] - base_center_[s];
    r2 += d * d;
  }
  return r2;
}

bool Cylinder::contains(const Vec3& p) const {
  if (!is_disk() && !in_half_open(axial(p), 0.0, height_, tolerance_)) return false;
  if (dimension_ == 2 && !is_disk()) {
    // Axial section: the across-axis coordinate is a half-open interval.
    const auto b = static_cast<std::size_t>(1 - axis_);
    return in_half_open(p[b] - base_center_[b], -radius_, radius_, tolerance_);
  }
  const double r = radius_ - tolerance_;
  return radial_sq(p) < r * r;
}

double Cylinder::depth(const Vec3& p) const {
  double radial_depth;
  if (dimension_ == 2 && !is_disk()) {
    const auto b = static_cast<std::size_t>(1 - axis_);
    radial_depth = radius_ - std::abs(p[b] - base_center_[b]);
  } else {
    radial_depth = radius_ - std::sqrt(radial_sq(p));
  }
  if (is_disk()) return radial_depth;
  const double s = axial(p);
  return std::min({radial_depth, s, height_ - s});
}

double Cylinder::outside_distance(const Vec3& p) const {
  double radial_gap;
  if (dimension_ == 2 && !is_disk()) {
    const auto b = static_cast<std::size_t>(1 - axis_);
    radial_gap = std::abs(p[b] - base_center_[b]) - radius_;
  } else {
    radial_gap = std::sqrt(radial_sq(p)) - radius_;
  }
  double d = std::max(0.0, radial_gap);
  if (!is_disk()) {
    const double s = axial(p);
    d = std::max({d, -s, s - height_});
  }
  return d;
}

Box Cylinder::bounds() const {
  Vec3 lo = base_center_, hi = base_center_;
  for (int a = 0; a < dimension_; ++a) {
    const auto s = static_cast<std::size_t>(a);
    if (a == axis_) {
      hi[s] += height_;
    } else {
      lo[s] -= radius_;
      hi[s] += radius_;
    }
  }
  return Box(lo, hi, dimension_);
}

std::string Cylinder::describe() const {
  if (is_disk())
    return fmt::format("disk(center=({}, {}), r={})", base_center_[0], base_center_[1], radius_);
  if (dimension_ == 2)
    return fmt::format("cylinder section(base=({}, {}), axis {}, r={}, h={})", base_center_[0], base_center_[1],
                       kAxisName[axis_], radius_, height_);
  return fmt::format("cylinder(base=({}, {}, {}), axis {}, r={}, h={})", base_center_[0], base_center_[1],
                     base_center_[2], kAxisName[axis_], radius_, height_);
}

// ---------------------------------------------------------------- Sphere

Sphere::Sphere(const Vec3& center, double radius, int dimension)
    : Shape(dimension), center_(center), radius_(radius) {
  if (!finite(center, dimension)) throw InputError("sphere: centre must be finite");
  if (!std::isfinite(radius) || radius <= 0.0)
    throw InputError(fmt::format("sphere: radius must be positive, got {}", radius));
  if (dimension == 2) center_[2] = 0.0;
  tolerance_ = kShapeTolerance * std::max(max_abs(center_, dimension), 2.0 * radius);
}

double Sphere::distance(const Vec3& p) const {
  double r2 = 0.0;
  for (int a = 0; a < dimension_; ++a) {
    const auto s = static_cast<std::size_t>(a);
    const double d = p[s] - center_[s];
    r2 += d * d;
  }
  return std::sqrt(r2);
}

bool Sphere::contains(const Vec3& p) const {
  double r2 = 0.0;
  for (int a = 0; a < dimension_; ++a) {
    const auto s = static_cast<std::size_t>(a);
    const double d = p[s] - center_[s];
    r2 += d * d;
  }
  const double r = radius_ - tolerance_;
  return r2 < r * r;
}

double Sphere::depth(const Vec3& p) const { return radius_ - distance(p); }

double Sphere::outside_distance(const Vec3& p) const { return std::max(0.0, distance(p) - radius_); }

Box Sphere::bounds() const {
  const Vec3 r{radius_, radius_, dimension_ == 3 ? radius_ : 0.0};
  return Box(center_ - r, center_ + r, dimension_);  // z ignored in 2-D
}

std::string Sphere::describe() const {
  if (dimension_ == 2) return fmt::format("disk(center=({}, {}), r={})", center_[0], center_[1], radius_);
  return fmt::format("sphere(center=({}, {}, {}), r={})", center_[0], center_[1], center_[2], radius_);
}

}  // namespace mpsoil
