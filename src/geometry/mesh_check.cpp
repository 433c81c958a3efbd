#include "geometry/mesh_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <unordered_map>

namespace mpsoil {

namespace {

std::string point_text(const Vec3& p) { return fmt::format("({:g}, {:g}, {:g})", p[0], p[1], p[2]); }

bool finite(const Triangle& t) {
  for (const auto& v : t)
    for (const double c : v)
      if (!std::isfinite(c)) return false;
  return true;
}

// Exact matching of corners: the key is the bit pattern (with −0 made +0).
struct VertexKey {
  std::array<std::uint64_t, 3> bits;
  bool operator==(const VertexKey&) const = default;
};
struct VertexKeyHash {
  std::size_t operator()(const VertexKey& k) const {
    std::uint64_t h = 1469598103934665603ull;
    for (const auto b : k.bits) h = (h ^ b) * 1099511628211ull ^ (b >> 29);
    return static_cast<std::size_t>(h);
  }
};
VertexKey key_of(const Vec3& p) {
  VertexKey k{};
  for (std::size_t a = 0; a < 3; ++a) {
    const double c = p[a] + 0.0;  // −0 → +0
    std::memcpy(&k.bits[a], &c, sizeof c);
  }
  return k;
}

struct EdgeUse {
  std::uint64_t key;  // (smaller vertex << 32) | larger vertex
  std::uint32_t triangle;
  bool forward;       // listed from the smaller to the larger vertex
};

// Counts an issue and remembers its first (lowest-numbered) place.
struct Tally {
  std::size_t count = 0;
  std::size_t first_triangle = SIZE_MAX;
  std::string first;
  void add(std::size_t triangle, const std::function<std::string()>& where) {
    ++count;
    if (triangle < first_triangle) {
      first_triangle = triangle;
      first = where();
    }
  }
};

}  // namespace

MeshCheck check_mesh(const TriangleSoup& soup) {
  MeshCheck c;
  auto add_issue = [&](const Tally& t, std::string what, MeshIssue::Severity s) {
    if (t.count > 0) c.issues.push_back({std::move(what), t.count, t.first, s});
  };

  Tally nonfinite;
  for (std::size_t t = 0; t < soup.triangles.size(); ++t)
    if (!finite(soup.triangles[t]))
      nonfinite.add(t, [&] { return soup.where(t); });
  c.nonfinite = nonfinite.count;
  add_issue(nonfinite, "triangles with a coordinate that is not a finite number (NaN or infinity)",
            MeshIssue::Severity::Fatal);
  if (c.nonfinite > 0) return c;

  // Weld corners and drop collapsed triangles.
  std::unordered_map<VertexKey, std::uint32_t, VertexKeyHash> index;
  index.reserve(soup.triangles.size());
  Tally collapsed, zero_area;
  for (std::size_t t = 0; t < soup.triangles.size(); ++t) {
    const Triangle& tri = soup.triangles[t];
    std::array<std::uint32_t, 3> f{};
    for (std::size_t v = 0; v < 3; ++v) {
      const auto [it, added] = index.try_emplace(key_of(tri[v]), static_cast<std::uint32_t>(c.mesh.vertices.size()));
      if (added) c.mesh.vertices.push_back(tri[v]);
      f[v] = it->second;
    }
    if (f[0] == f[1] || f[1] == f[2] || f[2] == f[0]) {
      collapsed.add(t, [&] { return fmt::format("{} at {}", soup.where(t), point_text(tri[0])); });
      continue;
    }
    const Vec3 n = cross(tri[1] - tri[0], tri[2] - tri[0]);
    const double longest = std::max({dot(tri[1] - tri[0], tri[1] - tri[0]), dot(tri[2] - tri[1], tri[2] - tri[1]),
                                     dot(tri[0] - tri[2], tri[0] - tri[2])});
    if (norm(n) <= 1e-14 * longest)
      zero_area.add(t, [&] { return fmt::format("{} at {}", soup.where(t), point_text(tri[0])); });
    c.mesh.triangles.push_back(f);
    c.source.push_back(static_cast<std::uint32_t>(t));
  }
  c.collapsed = collapsed.count;
  c.zero_area = zero_area.count;
  add_issue(collapsed, "degenerate triangles with two corners at the same point (ignored)", MeshIssue::Severity::Note);
  add_issue(zero_area, "degenerate triangles of zero area (collinear corners; kept, they enclose nothing)",
            MeshIssue::Severity::Note);

  // Edges: each undirected edge with the triangles that use it.
  std::vector<EdgeUse> edges;
  edges.reserve(3 * c.mesh.triangles.size());
  for (std::size_t t = 0; t < c.mesh.triangles.size(); ++t) {
    const auto& f = c.mesh.triangles[t];
    for (std::size_t e = 0; e < 3; ++e) {
      const std::uint32_t a = f[e], b = f[(e + 1) % 3];
      const std::uint64_t lo = std::min(a, b), hi = std::max(a, b);
      edges.push_back({lo << 32 | hi, static_cast<std::uint32_t>(t), a < b});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.key != y.key ? x.key < y.key : x.triangle < y.triangle;
  });
  Tally boundary, nonmanifold, misoriented;
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].key == edges[i].key) ++j;
    const std::size_t uses = j - i;
    const std::size_t t = c.source[edges[i].triangle];
    auto where = [&] {
      const Vec3& a = c.mesh.vertices[edges[i].key >> 32];
      const Vec3& b = c.mesh.vertices[edges[i].key & 0xffffffffu];
      return fmt::format("{}, edge {} - {}", soup.where(t), point_text(a), point_text(b));
    };
    if (uses == 1) boundary.add(t, where);
    if (uses > 2) nonmanifold.add(t, where);
    if (uses == 2 && edges[i].forward == edges[i + 1].forward) misoriented.add(t, where);
    i = j;
  }
  c.boundary_edges = boundary.count;
  c.nonmanifold_edges = nonmanifold.count;
  c.misoriented_edges = misoriented.count;
  add_issue(boundary, "edges used by only one triangle (holes: the surface is not closed)", MeshIssue::Severity::Open);
  add_issue(nonmanifold, "edges shared by more than two triangles (the surface is not closed)",
            MeshIssue::Severity::Open);
  add_issue(misoriented,
            "edges whose two triangles list it in the same direction (the triangles disagree on which side is "
            "outside)",
            MeshIssue::Severity::Fatal);

  // Enclosed volume (divergence theorem), about the bounding-box centre for accuracy.
  Vec3 lo = c.mesh.vertices.empty() ? Vec3{} : c.mesh.vertices[0], hi = lo;
  for (const auto& v : c.mesh.vertices)
    for (std::size_t a = 0; a < 3; ++a) lo[a] = std::min(lo[a], v[a]), hi[a] = std::max(hi[a], v[a]);
  const Vec3 centre = 0.5 * (lo + hi);
  double six_volume = 0.0;
  for (std::size_t t = 0; t < c.mesh.triangles.size(); ++t) {
    const Triangle tri = c.mesh.corners(t);
    six_volume += dot(tri[0] - centre, cross(tri[1] - centre, tri[2] - centre));
  }
  c.volume = six_volume / 6.0;
  const Vec3 ext = hi - lo;
  const double box_volume = ext[0] * ext[1] * ext[2];
  if (c.mesh.triangles.empty() || !(std::abs(c.volume) > 1e-9 * box_volume)) {
    c.issues.push_back({"the surface encloses no volume (flat, or its parts cancel out)", 1,
                        fmt::format("bounding box {} - {}", point_text(lo), point_text(hi)),
                        MeshIssue::Severity::Fatal});
  } else if (c.volume < 0.0) {
    for (auto& f : c.mesh.triangles) std::swap(f[1], f[2]);
    c.volume = -c.volume;
    c.reversed = true;
    c.issues.push_back({"triangles facing inward: the whole mesh was inside out and has been reversed",
                        c.mesh.triangles.size(), "every triangle", MeshIssue::Severity::Note});
  }
  return c;
}

std::string unusable_reason(const MeshCheck& check, bool allow_open) {
  std::string out;
  bool open = false;
  const bool misoriented = check.misoriented_edges > 0;
  for (const auto& i : check.issues) {
    const bool blocks = i.severity == MeshIssue::Severity::Fatal || (i.severity == MeshIssue::Severity::Open && !allow_open);
    if (!blocks) continue;
    open = open || i.severity == MeshIssue::Severity::Open;
    out += fmt::format("\n  {} x {}; first: {}", i.count, i.what, i.first);
  }
  if (misoriented)
    out += "\n  make the triangles agree (\"recalculate normals\" or \"unify orientation\" in the CAD or mesh tool) "
           "and export the mesh again";
  if (open)
    out += "\n  repair the mesh (close its holes), or set allow_open_mesh = true in this body to build it anyway "
           "(a point is then inside where at least half of six axis rays from it see it inside)";
  return out;
}

}  // namespace mpsoil
