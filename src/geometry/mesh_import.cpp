#include "geometry/mesh_import.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "geometry/stl_reader.hpp"

namespace mpsoil {

Vec3 MeshTransform::apply(const Vec3& p) const {
  Vec3 q = (unit * scale) * p;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const double angle = rotation_deg[axis] * std::numbers::pi / 180.0;
    if (angle == 0.0) continue;
    const double c = std::cos(angle), s = std::sin(angle);
    const std::size_t u = (axis + 1) % 3, v = (axis + 2) % 3;  // right-handed: rotates u towards v
    const double qu = c * q[u] - s * q[v], qv = s * q[u] + c * q[v];
    q[u] = qu;
    q[v] = qv;
  }
  return q + translation;
}

ImportedMesh import_mesh(const std::filesystem::path& file, const MeshTransform& transform, bool allow_open) {
  const TriangleSoup soup = read_stl(file);
  ImportedMesh m;
  m.file = file;
  m.binary = soup.binary;
  m.file_triangles = soup.triangles.size();
  m.allow_open = allow_open;
  m.check = check_mesh(soup);
  if (const std::string why = unusable_reason(m.check, allow_open); !why.empty())
    throw InputError(SourceLocation{file.string()}, fmt::format("no body can be made from this mesh:{}", why));
  m.mesh = std::move(m.check.mesh);
  m.check.mesh = {};
  for (auto& v : m.mesh.vertices) {
    v = transform.apply(v);
    for (const double c : v)
      if (!std::isfinite(c))
        throw InputError(SourceLocation{file.string()},
                         "a vertex is not finite after the unit and transform; check unit, scale and translation");
  }
  m.lo = m.hi = m.mesh.vertices.front();
  for (const auto& v : m.mesh.vertices)
    for (std::size_t a = 0; a < 3; ++a) m.lo[a] = std::min(m.lo[a], v[a]), m.hi[a] = std::max(m.hi[a], v[a]);
  return m;
}

std::vector<std::string> ImportedMesh::report() const {
  std::vector<std::string> out;
  out.push_back(fmt::format("mesh {}: {} STL, {} triangles, {} vertices, {}{}", file.filename().string(),
                            binary ? "binary" : "ASCII", file_triangles, mesh.vertices.size(),
                            check.closed() ? "closed" : "open (allow_open_mesh)",
                            check.reversed ? ", reversed to face outward" : ", outward"));
  out.push_back(fmt::format("bounding box [{:.6g}, {:.6g}] x [{:.6g}, {:.6g}] x [{:.6g}, {:.6g}] m (size {:.6g} x "
                            "{:.6g} x {:.6g} m)",
                            lo[0], hi[0], lo[1], hi[1], lo[2], hi[2], hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]));
  for (const auto& i : check.issues) out.push_back(fmt::format("note: {} x {}; first: {}", i.count, i.what, i.first));
  return out;
}

}  // namespace mpsoil
