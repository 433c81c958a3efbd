#include "geometry/mesh_distance.hpp"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace mpsoil {

namespace {
double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = dot(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return norm(p - (a + t * ab));
}
}  // namespace

double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Closest point by Voronoi regions of the triangle (Ericson, Real-Time Collision Detection, 5.1.5).
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return norm(ap);
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return norm(bp);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return norm(ap - (d1 / (d1 - d3)) * ab);
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return norm(cp);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return norm(ap - (d2 / (d2 - d6)) * ac);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return norm(bp - ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b));
  const double denom = 1.0 / (va + vb + vc);
  if (!std::isfinite(denom)) {  // zero-area triangle: nearest of its edges
    return std::min({point_segment_distance(p, a, b), point_segment_distance(p, b, c),
                     point_segment_distance(p, c, a)});
  }
  const Vec3 q = a + (vb * denom) * ab + (vc * denom) * ac;
  return norm(p - q);
}

namespace {
// Fewest cells worth having; the grid grows its cells beyond `reach` to stay under the cap.
constexpr double kMaxCells = 4.0e6;
}  // namespace

MeshDistance::MeshDistance(const TriangleMesh& mesh, double reach) : mesh_(mesh), reach_(reach) {
  if (!(reach > 0.0) || !std::isfinite(reach)) throw std::invalid_argument("MeshDistance: reach must be positive");
  Vec3 lo = mesh.vertices.empty() ? Vec3{} : mesh.vertices[0], hi = lo;
  for (const auto& v : mesh.vertices)
    for (std::size_t a = 0; a < 3; ++a) lo[a] = std::min(lo[a], v[a]), hi[a] = std::max(hi[a], v[a]);
  for (std::size_t a = 0; a < 3; ++a) lo[a] -= reach, hi[a] += reach;
  const Vec3 ext = hi - lo;
  cell_ = std::max(reach, std::cbrt(ext[0] * ext[1] * ext[2] / kMaxCells));
  origin_ = lo;
  for (std::size_t a = 0; a < 3; ++a) cells_[a] = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(ext[a] / cell_)));
  const auto ncells = static_cast<std::size_t>(cells_[0] * cells_[1] * cells_[2]);
  // A point of a cell is within reach of a triangle only if the cell centre is within reach + half the diagonal.
  const double near = reach + 0.5 * std::sqrt(3.0) * cell_;

  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;  // (cell, triangle)
  const auto nt = static_cast<std::ptrdiff_t>(mesh.triangles.size());
#pragma omp parallel
  {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> local;
#pragma omp for schedule(dynamic, 256) nowait
    for (std::ptrdiff_t t = 0; t < nt; ++t) {
      const Triangle tri = mesh.corners(static_cast<std::size_t>(t));
      std::array<std::int64_t, 3> c0{}, c1{};
      for (std::size_t a = 0; a < 3; ++a) {
        const double tlo = std::min({tri[0][a], tri[1][a], tri[2][a]}) - reach;
        const double thi = std::max({tri[0][a], tri[1][a], tri[2][a]}) + reach;
        c0[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((tlo - origin_[a]) / cell_)), 0, cells_[a] - 1);
        c1[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((thi - origin_[a]) / cell_)), 0, cells_[a] - 1);
      }
      for (std::int64_t k = c0[2]; k <= c1[2]; ++k)
        for (std::int64_t j = c0[1]; j <= c1[1]; ++j)
          for (std::int64_t i = c0[0]; i <= c1[0]; ++i) {
            const Vec3 centre{origin_[0] + (static_cast<double>(i) + 0.5) * cell_,
                              origin_[1] + (static_cast<double>(j) + 0.5) * cell_,
                              origin_[2] + (static_cast<double>(k) + 0.5) * cell_};
            if (point_triangle_distance(centre, tri[0], tri[1], tri[2]) <= near)
              local.emplace_back(static_cast<std::uint32_t>((k * cells_[1] + j) * cells_[0] + i),
                                 static_cast<std::uint32_t>(t));
          }
    }
#pragma omp critical
    pairs.insert(pairs.end(), local.begin(), local.end());
  }
  std::sort(pairs.begin(), pairs.end());
  start_.assign(ncells + 1, 0);
  for (const auto& pr : pairs) ++start_[pr.first + 1];
  for (std::size_t c = 0; c < ncells; ++c) start_[c + 1] += start_[c];
  triangles_.resize(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) triangles_[i] = pairs[i].second;
}

std::size_t MeshDistance::cell_of(const Vec3& p) const {
  std::array<std::int64_t, 3> c{};
  for (std::size_t a = 0; a < 3; ++a) {
    const double t = std::floor((p[a] - origin_[a]) / cell_);
    if (!(t >= 0.0) || t >= static_cast<double>(cells_[a])) return SIZE_MAX;
    c[a] = static_cast<std::int64_t>(t);
  }
  return static_cast<std::size_t>((c[2] * cells_[1] + c[1]) * cells_[0] + c[0]);
}

double MeshDistance::distance(const Vec3& p) const {
  const std::size_t cell = cell_of(p);
  if (cell == SIZE_MAX) return reach_;
  double best = reach_;
  for (std::uint64_t i = start_[cell]; i < start_[cell + 1]; ++i) {
    const Triangle tri = mesh_.corners(triangles_[i]);
    best = std::min(best, point_triangle_distance(p, tri[0], tri[1], tri[2]));
  }
  return best;
}

std::vector<std::uint32_t> MeshDistance::triangles_within(const Vec3& p, double r) const {
  std::vector<std::uint32_t> out;
  const std::size_t cell = cell_of(p);
  if (cell == SIZE_MAX) return out;
  for (std::uint64_t i = start_[cell]; i < start_[cell + 1]; ++i) {
    const Triangle tri = mesh_.corners(triangles_[i]);
    if (point_triangle_distance(p, tri[0], tri[1], tri[2]) < r) out.push_back(triangles_[i]);
  }
  return out;  // cells list triangles in index order (pairs were sorted)
}

}  // namespace mpsoil
