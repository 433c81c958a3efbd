#include "geometry/mesh_patches.hpp"

#include <cmath>

namespace mpsoil {

Vec3 mesh_wall_patch(const TriangleMesh& mesh, const MeshDistance& near, const Vec3& p, double spacing, double area) {
  constexpr double kSameFace = 0.70710678118654752;  // cos 45°
  struct Face {
    Vec3 first;  // normal of its first triangle
    Vec3 sum;
  };
  std::vector<Face> faces;
  for (const std::uint32_t t : near.triangles_within(p, spacing)) {
    const Triangle tri = mesh.corners(t);
    const Vec3 n = cross(tri[1] - tri[0], tri[2] - tri[0]);
    const double len = norm(n);
    if (!(len > 0.0)) continue;
    const Vec3 unit = (1.0 / len) * n;
    bool placed = false;
    for (auto& f : faces)
      if (dot(f.first, unit) > kSameFace) {
        f.sum = f.sum + unit;
        placed = true;
        break;
      }
    if (!placed) faces.push_back({unit, unit});
  }
  Vec3 an{0.0, 0.0, 0.0};
  for (const auto& f : faces) an = an + (area / norm(f.sum)) * f.sum;
  return an;
}

}  // namespace mpsoil
