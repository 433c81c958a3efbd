// CAD import, geometry side: the STL reader (format told by content), the
// mesh checks, the exact inside test and bodies from meshes. Inside tests are
// checked against the primitive shapes (whose half-open convention a mesh of
// a box must reproduce exactly, also with lattice points on its faces, edges
// and corners) and against the test's own brute-force evaluation of every
// point on its own (MeshInside::contains).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <numbers>
#include <random>
#include <string>

#include "core/error.hpp"
#include "geometry/body_builder.hpp"
#include "geometry/mesh_bodies.hpp"
#include "geometry/mesh_check.hpp"
#include "geometry/mesh_distance.hpp"
#include "geometry/mesh_import.hpp"
#include "geometry/mesh_inside.hpp"
#include "geometry/shapes.hpp"
#include "geometry/stl_reader.hpp"

using namespace mpsoil;

namespace {

// Closed, outward triangles of the box [lo, hi], two per face (diagonals through corners).
std::vector<Triangle> box_triangles(const Vec3& lo, const Vec3& hi) {
  auto c = [&](int i, int j, int k) { return Vec3{i ? hi[0] : lo[0], j ? hi[1] : lo[1], k ? hi[2] : lo[2]}; };
  const std::array<std::array<Vec3, 4>, 6> quads = {{
      {c(0, 0, 0), c(0, 1, 0), c(1, 1, 0), c(1, 0, 0)},
      {c(0, 0, 1), c(1, 0, 1), c(1, 1, 1), c(0, 1, 1)},
      {c(0, 0, 0), c(1, 0, 0), c(1, 0, 1), c(0, 0, 1)},
      {c(0, 1, 0), c(0, 1, 1), c(1, 1, 1), c(1, 1, 0)},
      {c(0, 0, 0), c(0, 0, 1), c(0, 1, 1), c(0, 1, 0)},
      {c(1, 0, 0), c(1, 1, 0), c(1, 1, 1), c(1, 0, 1)},
  }};
  std::vector<Triangle> t;
  for (const auto& q : quads) {
    t.push_back({q[0], q[1], q[2]});
    t.push_back({q[0], q[2], q[3]});
  }
  return t;
}

// Closed, outward triangles of a cylinder along z (base centre c, `segments` facets, `rings` along z).
std::vector<Triangle> cylinder_triangles(const Vec3& c, double r, double h, int segments, int rings) {
  std::vector<Triangle> t;
  auto at = [&](int i, int k) {
    const double a = 2.0 * std::numbers::pi * i / segments;
    return Vec3{c[0] + r * std::cos(a), c[1] + r * std::sin(a), c[2] + h * k / rings};
  };
  const Vec3 top = c + Vec3{0, 0, h};
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    for (int k = 0; k < rings; ++k) {
      t.push_back({at(i, k), at(j, k + 1), at(i, k + 1)});
      t.push_back({at(i, k), at(j, k), at(j, k + 1)});
    }
    t.push_back({top, at(i, rings), at(j, rings)});
    t.push_back({c, at(j, 0), at(i, 0)});
  }
  return t;
}

TriangleSoup soup_of(const std::vector<Triangle>& t) {
  TriangleSoup s;
  s.triangles = t;
  return s;
}

TriangleMesh mesh_of(const std::vector<Triangle>& t) {
  MeshCheck c = check_mesh(soup_of(t));
  EXPECT_TRUE(unusable_reason(c, false).empty()) << unusable_reason(c, false);
  return c.mesh;
}

std::string ascii_stl(const std::vector<Triangle>& tris, const std::string& eol = "\n") {
  std::string s = "solid test" + eol;
  for (const auto& t : tris) {
    s += "  facet normal 0 0 0" + eol + "    outer loop" + eol;
    for (const auto& v : t) s += fmt::format("      vertex {:.17g} {:.17g} {:.17g}", v[0], v[1], v[2]) + eol;
    s += "    endloop" + eol + "  endfacet" + eol;
  }
  return s + "endsolid test" + eol;
}

std::string binary_stl(const std::vector<Triangle>& tris, const std::string& header = "test") {
  std::string s = header;
  s.resize(80, ' ');
  const auto n = static_cast<std::uint32_t>(tris.size());
  s.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : tris) {
    float f[12] = {0, 0, 0};
    for (std::size_t v = 0; v < 3; ++v)
      for (std::size_t a = 0; a < 3; ++a) f[3 + 3 * v + a] = static_cast<float>(t[v][a]);
    s.append(reinterpret_cast<const char*>(f), sizeof f);
    s.append(2, '\0');
  }
  return s;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Rotates p by angle about the unit axis u (Rodrigues).
Vec3 rotate(const Vec3& p, const Vec3& u, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return c * p + s * cross(u, p) + ((1 - c) * dot(u, p)) * u;
}

}  // namespace

// ---------------------------------------------------------------- reader

TEST(StlReader, AsciiAndBinaryGiveTheSameTriangles) {
  const auto tris = box_triangles({0, 0, 0}, {1, 2, 4});  // exact in float32
  const TriangleSoup a = parse_stl(ascii_stl(tris), "a.stl");
  const TriangleSoup b = parse_stl(binary_stl(tris), "b.stl");
  const TriangleSoup crlf = parse_stl(ascii_stl(tris, "\r\n"), "c.stl");
  EXPECT_FALSE(a.binary);
  EXPECT_TRUE(b.binary);
  ASSERT_EQ(a.triangles.size(), 12u);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.triangles, crlf.triangles);
  EXPECT_EQ(a.triangles, tris);
  EXPECT_EQ(a.lines.front(), 2u);  // the first 'facet' is on line 2
  EXPECT_EQ(a.where(1), "triangle 2 (line 9)");
  EXPECT_EQ(b.where(1), "triangle 2");
}

TEST(StlReader, FormatIsToldByContentNotName) {
  const auto tris = box_triangles({0, 0, 0}, {1, 1, 1});
  // A binary file whose header starts with "solid" (as some exporters write it).
  const TriangleSoup b = parse_stl(binary_stl(tris, "solid part exported by a CAD tool"), "part.ascii");
  EXPECT_TRUE(b.binary);
  EXPECT_EQ(b.triangles, tris);
  // Several solids in one file; upper-case keywords.
  const std::string two = ascii_stl(tris) + ascii_stl(box_triangles({2, 0, 0}, {3, 1, 1}));
  EXPECT_EQ(parse_stl(two, "two.bin").triangles.size(), 24u);
  std::string shout =
      "SOLID X\nFACET NORMAL 0 0 1\nOUTER LOOP\nVERTEX 0 0 0\nVERTEX 1 0 0\nVERTEX +0 1e0 0\n"
      "ENDLOOP\nENDFACET\nENDSOLID X\n";
  const TriangleSoup s = parse_stl(shout, "s.stl");
  ASSERT_EQ(s.triangles.size(), 1u);
  EXPECT_EQ(s.triangles[0][2], (Vec3{0, 1, 0}));
}

TEST(StlReader, BrokenFilesGiveClearErrors) {
  const std::string good = binary_stl(box_triangles({0, 0, 0}, {1, 1, 1}));
  EXPECT_NE(error_of([] { parse_stl("", "e.stl"); }).find("e.stl: the file is empty"), std::string::npos);
  const std::string truncated = error_of([&] { parse_stl(good.substr(0, 300), "t.stl"); });
  EXPECT_NE(truncated.find(
                "declares 12 triangles, which take 84 + 50 x 12 = 684 bytes, but the file has 300 bytes"),
            std::string::npos)
      << truncated;
  // A declared count of 2^32 − 1 is refused from the size alone (no allocation from the count).
  std::string huge = good;
  const std::uint32_t big = 0xFFFFFFFFu;
  std::memcpy(huge.data() + 80, &big, 4);
  EXPECT_NE(error_of([&] { parse_stl(huge, "h.stl"); }).find("declares 4294967295 triangles"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_stl("hello\nworld\n", "x.stl"); }).find("not an ASCII STL"),
            std::string::npos);
  EXPECT_NE(
      error_of([] { parse_stl(std::string("\x01\x02\x03", 3), "x.stl"); }).find("too short for a binary STL"),
      std::string::npos);
  EXPECT_NE(error_of([] { parse_stl("solid x\nendsolid x\n", "x.stl"); }).find("no facets"),
            std::string::npos);
  const std::string cut =
      error_of([] { parse_stl("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0", "c.stl"); });
  EXPECT_NE(cut.find("c.stl:4: ASCII STL: the file ends where a vertex coordinate was expected"),
            std::string::npos)
      << cut;
  // NaN and overflowing numbers are read; the mesh check refuses them with their place.
  const TriangleSoup nan = parse_stl(
      "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex nan 0 0\n"
      "vertex 0 1e999 0\nendloop\nendfacet\nendsolid\n",
      "n.stl");
  const MeshCheck c = check_mesh(nan);
  EXPECT_EQ(c.nonfinite, 1u);
  EXPECT_NE(unusable_reason(c, true).find("first: triangle 1 (line 2)"), std::string::npos)
      << unusable_reason(c, true);
  EXPECT_NE(error_of([] { read_stl("/nonexistent/part.stl"); }).find("does not exist"), std::string::npos);
}

// ---------------------------------------------------------------- checks

TEST(MeshCheck, ClosedOutwardCubeHasNoIssues) {
  const MeshCheck c = check_mesh(soup_of(box_triangles({0, 0, 0}, {2, 3, 4})));
  EXPECT_TRUE(c.closed());
  EXPECT_TRUE(c.issues.empty());
  EXPECT_EQ(c.mesh.vertices.size(), 8u);
  EXPECT_EQ(c.mesh.triangles.size(), 12u);
  EXPECT_NEAR(c.volume, 24.0, 1e-12);
  EXPECT_FALSE(c.reversed);
}

TEST(MeshCheck, EveryProblemIsCountedAndLocated) {
  auto tris = box_triangles({0, 0, 0}, {1, 1, 1});
  // A hole: one triangle missing -> its 3 edges are used once.
  auto holed = tris;
  holed.pop_back();
  MeshCheck c = check_mesh(soup_of(holed));
  EXPECT_EQ(c.boundary_edges, 3u);
  EXPECT_FALSE(c.closed());
  EXPECT_NE(unusable_reason(c, false).find("allow_open_mesh = true"), std::string::npos);
  EXPECT_TRUE(unusable_reason(c, true).empty());
  // One triangle flipped -> its 3 edges are listed twice in the same direction.
  auto flipped = tris;
  std::swap(flipped[4][1], flipped[4][2]);
  c = check_mesh(soup_of(flipped));
  EXPECT_EQ(c.misoriented_edges, 3u);
  EXPECT_NE(unusable_reason(c, true).find("first: triangle "), std::string::npos);
  // A duplicated triangle -> 3 edges used by three triangles (and 3 misoriented? no: same direction twice).
  auto doubled = tris;
  doubled.push_back(tris[0]);
  c = check_mesh(soup_of(doubled));
  EXPECT_EQ(c.nonmanifold_edges, 3u);
  // Degenerate triangles: a collapsed one is dropped, a collinear sliver kept; both reported.
  auto degenerate = tris;
  degenerate.push_back({Vec3{0, 0, 0}, Vec3{0, 0, 0}, Vec3{1, 0, 0}});
  c = check_mesh(soup_of(degenerate));
  EXPECT_EQ(c.collapsed, 1u);
  EXPECT_EQ(c.mesh.triangles.size(), 12u);
  EXPECT_TRUE(c.closed());
  EXPECT_NE(c.issues.at(0).first.find("triangle 13"), std::string::npos);
  // Inside out: all triangles reversed, reported, volume positive.
  auto inverted = tris;
  for (auto& t : inverted) std::swap(t[1], t[2]);
  c = check_mesh(soup_of(inverted));
  EXPECT_TRUE(c.reversed);
  EXPECT_NEAR(c.volume, 1.0, 1e-12);
  EXPECT_TRUE(unusable_reason(c, false).empty());
  const MeshCheck straight = check_mesh(soup_of(tris));
  EXPECT_EQ(c.mesh.triangles.size(), straight.mesh.triangles.size());
}

// ---------------------------------------------------------------- inside test

TEST(MeshInside, BoxMeshGivesExactlyTheBoxPointsAlsoOnFacesEdgesAndCorners) {
  // Box corners on lattice points (faces, edges, corners and the face diagonals
  // of the triangulation pass through lattice points) and on half-steps, random.
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> lo(-12, 12), len(1, 9), half(0, 1);
  const double h = 0.003;
  const Lattice lattice{3, h, {0, 0, 0}};
  for (int trial = 0; trial < 60; ++trial) {
    Vec3 a{}, b{};
    for (std::size_t k = 0; k < 3; ++k) {
      const double shift = half(rng) ? 0.5 : 0.0;  // 0.5: faces through lattice points
      a[k] = (lo(rng) + shift) * h;
      b[k] = a[k] + len(rng) * h;
    }
    const Box box(a, b, 3);
    const TriangleMesh mesh = mesh_of(box_triangles(a, b));
    const MeshInside inside(mesh, lattice, false);
    const LatticeBlock block = mesh_block(mesh, lattice);
    const auto mask = inside.block_mask(block);
    std::size_t n = 0, count = 0;
    for (auto k = block.range[2].first; k <= block.range[2].last; ++k)
      for (auto j = block.range[1].first; j <= block.range[1].last; ++j)
        for (auto i = block.range[0].first; i <= block.range[0].last; ++i, ++n) {
          const Vec3 p = lattice.point(i, j, k);
          ASSERT_EQ(mask[n] != 0, box.contains(p))
              << box.describe() << " at " << p[0] << " " << p[1] << " " << p[2];
          ASSERT_EQ(inside.contains(p), box.contains(p));
          count += mask[n];
        }
    EXPECT_EQ(count, lattice_block(lattice, a, b).count());
  }
}

TEST(MeshInside, RotatedMeshesAgreeWithPointByPointTestAndGeometry) {
  // A cube and a sphere-like cylinder, rotated arbitrarily: the column method
  // agrees with testing each point on its own, and with the exact solid away
  // from round-off distance of its surface.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double h = 0.01;
  const Lattice lattice{3, h, {0, 0, 0}};
  for (int trial = 0; trial < 6; ++trial) {
    Vec3 axis{u(rng), u(rng), u(rng)};
    axis = (1.0 / norm(axis)) * axis;
    const double angle = 3.0 * u(rng);
    const Vec3 shift{0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)};
    auto tris = trial % 2 ? cylinder_triangles({0, 0, -0.1}, 0.08, 0.2, 40, 3)
                          : box_triangles({-0.1, -0.07, -0.05}, {0.1, 0.07, 0.05});
    for (auto& t : tris)
      for (auto& v : t) v = rotate(v, axis, angle) + shift;
    const TriangleMesh mesh = mesh_of(tris);
    const MeshInside inside(mesh, lattice, false);
    const LatticeBlock block = mesh_block(mesh, lattice);
    const auto mask = inside.block_mask(block);
    std::size_t n = 0, count = 0;
    for (auto k = block.range[2].first; k <= block.range[2].last; ++k)
      for (auto j = block.range[1].first; j <= block.range[1].last; ++j)
        for (auto i = block.range[0].first; i <= block.range[0].last; ++i, ++n) {
          const Vec3 p = lattice.point(i, j, k);
          ASSERT_EQ(mask[n] != 0, inside.contains(p)) << trial;
          count += mask[n];
          if (trial % 2 == 0) {
            const Vec3 q = rotate(p - shift, axis, -angle);  // back in the box's frame
            const double margin =
                std::min({0.1 - std::abs(q[0]), 0.07 - std::abs(q[1]), 0.05 - std::abs(q[2])});
            if (std::abs(margin) > 1e-9) {
              ASSERT_EQ(mask[n] != 0, margin > 0) << trial;
            }
          }
        }
    const double volume =
        trial % 2 ? 0.08 * 0.08 * 0.2 * 20 * std::sin(2 * std::numbers::pi / 40) : 0.2 * 0.14 * 0.1;
    EXPECT_NEAR(static_cast<double>(count) * h * h * h, volume, 0.08 * volume) << trial;
  }
}

TEST(MeshInside, OpenMeshWithAHoleStillFillsByTheSixRayRule) {
  const double h = 0.01;
  const Lattice lattice{3, h, {0, 0, 0}};
  auto tris = box_triangles({0.001, 0.002, 0.003}, {0.151, 0.102, 0.083});
  const TriangleMesh closed = mesh_of(tris);
  tris.erase(tris.begin() + 3);  // a hole in the top face
  MeshCheck holed = check_mesh(soup_of(tris));
  ASSERT_FALSE(holed.closed());
  const LatticeBlock block = mesh_block(closed, lattice);
  EXPECT_EQ(MeshInside(holed.mesh, lattice, true).block_mask(block),
            MeshInside(closed, lattice, false).block_mask(block));
  // The six-ray rule on a closed mesh is the closed rule.
  EXPECT_EQ(MeshInside(closed, lattice, true).block_mask(block),
            MeshInside(closed, lattice, false).block_mask(block));
}

TEST(MeshInside, MeshFarFromTheOriginIsRefused) {
  const TriangleMesh mesh = mesh_of(box_triangles({1e4, 0, 0}, {1e4 + 1, 1, 1}));
  EXPECT_NE(error_of([&] {
              MeshInside(mesh, Lattice{3, 0.001, {0, 0, 0}}, false);
            }).find("check the mesh unit"),
            std::string::npos);
}

// ---------------------------------------------------------------- bodies

TEST(MeshBodies, BoxMeshWallAndFillMatchThePrimitives) {
  const double h = 0.003;
  const Lattice lattice{3, h, {0, 0, 0}};
  const Vec3 lo{-0.04, -0.04, -0.01}, hi{0.04, 0.04, 0.0};
  const TriangleMesh mesh = mesh_of(box_triangles(lo, hi));
  ParticleSet from_mesh(3), from_box(3);
  const WallCounts wm = add_mesh_wall(from_mesh, mesh, false, lattice, 2, 1, 0, 0);
  const WallCounts wb = add_solid_wall(from_box, Box(lo, hi, 3), lattice, 2, 1, 0, 0);
  EXPECT_EQ(wm.wall, wb.wall);
  EXPECT_EQ(wm.dummy, wb.dummy);
  ASSERT_EQ(from_mesh.size(), from_box.size());
  for (std::size_t i = 0; i < from_box.size(); ++i) {
    ASSERT_EQ(from_mesh.position(i), from_box.position(i));
    ASSERT_EQ(from_mesh.role[i], from_box.role[i]);
  }
  ParticleSet fm(3), fb(3);
  EXPECT_EQ(fill_mesh(fm, mesh, false, lattice, ParticleRole::Fluid, 0, 0),
            fill_shape(fb, Box(lo, hi, 3), lattice, ParticleRole::Fluid, 0, 0));
  EXPECT_EQ(fm.x, fb.x);
  EXPECT_EQ(fm.z, fb.z);
}

TEST(MeshBodies, CylinderMeshFillMatchesThePrimitiveAndOverlapsAreRemoved) {
  const double h = 0.001;
  const Lattice lattice{3, h, {0, 0, 0}};
  const TriangleMesh mesh = mesh_of(cylinder_triangles({0, 0, 0}, 0.025, 0.05, 256, 1));
  ParticleSet fm(3), fb(3);
  const std::size_t nm = fill_mesh(fm, mesh, false, lattice, ParticleRole::Fluid, 0, 0);
  const std::size_t nb =
      fill_shape(fb, Cylinder({0, 0, 0}, 2, 0.025, 0.05, 3), lattice, ParticleRole::Fluid, 0, 0);
  // The 256-gon is inscribed: it may only lose rim points, about 1e-4 of the area.
  EXPECT_LE(nm, nb);
  EXPECT_GT(static_cast<double>(nm), 0.999 * static_cast<double>(nb));
  // A plate mesh through the top of the specimen removes the same points as the primitive plate.
  const Vec3 lo{-0.03, -0.03, 0.04}, hi{0.03, 0.03, 0.06};
  const TriangleMesh plate = mesh_of(box_triangles(lo, hi));
  ParticleSet a = fb, b = fb;
  const std::size_t ra = remove_fluid_inside(a, plate, false, lattice);
  const std::size_t rb = remove_fluid_inside(b, Box(lo, hi, 3));
  EXPECT_GT(ra, 0u);
  EXPECT_EQ(ra, rb);
  EXPECT_EQ(a.z, b.z);
  // Particles off the lattice are tested on their own, by the same rule.
  ParticleSet off(3);
  off.add({0.0001, 0.0002, 0.05}, ParticleRole::Fluid, 0, 0);
  off.add({0.0001, 0.0002, 0.03}, ParticleRole::Fluid, 0, 0);
  off.add({0.0001, 0.0002, 0.05}, ParticleRole::Wall, 0, 0);
  EXPECT_EQ(remove_fluid_inside(off, plate, false, lattice), 1u);
  EXPECT_EQ(off.size(), 2u);
}

TEST(MeshBodies, DistanceIsExactForABoxInterior) {
  const TriangleMesh mesh = mesh_of(box_triangles({0, 0, 0}, {1, 2, 3}));
  const MeshDistance d(mesh, 0.4);
  EXPECT_DOUBLE_EQ(d.distance({0.1, 1.0, 1.5}), 0.1);
  EXPECT_NEAR(d.distance({0.5, 1.7, 2.8}), 0.2, 1e-15);  // nearest face: z = 3
  EXPECT_DOUBLE_EQ(d.distance({0.5, 1.0, 1.5}), 0.4);    // farther than the reach
  EXPECT_NEAR(point_triangle_distance({2, 2, 2}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}),
              std::sqrt(1.5 * 1.5 * 2 + 4.0), 1e-15);  // nearest: (0.5, 0.5, 0) on the long edge
}

TEST(MeshImport, TransformPlacesTheMesh) {
  MeshTransform t;
  t.unit = 0.001;
  t.scale = 2.0;
  t.rotation_deg = {0, 0, 90};
  t.translation = {1, 0, 0};
  const Vec3 p = t.apply({10, 0, 5});  // 10 mm along x -> 20 mm, turned onto +y, shifted 1 m along x
  EXPECT_NEAR(p[0], 1.0, 1e-15);
  EXPECT_NEAR(p[1], 0.02, 1e-15);
  EXPECT_NEAR(p[2], 0.01, 1e-15);
  t.rotation_deg = {90, 0, 0};  // about x: +y onto +z
  const Vec3 q = t.apply({0, 10, 0});
  EXPECT_NEAR(q[2], 0.02, 1e-15);
  t.rotation_deg = {0, 90, 0};  // about y: +z onto +x
  const Vec3 r = t.apply({0, 0, 10});
  EXPECT_NEAR(r[0], 1.02, 1e-15);
}

TEST(StlReader, DamagedFilesParseOrFailCleanly) {
  // Random truncations and byte changes of a valid ASCII and binary file:
  // each is read or refused with an InputError — never another exception —
  // and whatever is read goes through the mesh check.
  const auto tris = cylinder_triangles({0, 0, 0}, 1.0, 2.0, 12, 2);
  std::mt19937_64 rng(3);
  for (const std::string& good : {ascii_stl(tris), binary_stl(tris)}) {
    std::uniform_int_distribution<std::size_t> pos(0, good.size() - 1);
    for (int trial = 0; trial < 400; ++trial) {
      std::string bad = good;
      if (trial % 2) {
        bad.resize(pos(rng));
      } else {
        for (int k = 0; k < 1 + trial % 7; ++k) bad[pos(rng)] = static_cast<char>(rng() & 0xff);
      }
      try {
        const TriangleSoup s = parse_stl(bad, "damaged.stl");
        const MeshCheck c = check_mesh(s);
        (void)unusable_reason(c, false);
      } catch (const InputError&) {
      }
    }
  }
}
