// CAD import, scenario side: mesh bodies in scenario files (paths relative to
// the scenario, unit and transform, errors with file/line/key), mixed with
// primitive bodies, and the shipped examples/uct_from_stl against the
// primitive examples/uct_specimen_3d at the same l0 (particles, wall patches
// and the wall surface the no-slip mirror uses).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>

#include "core/error.hpp"
#include "scenario/loader.hpp"
#include "setup/particle_setup.hpp"
#include "solver/classic/wall_patches.hpp"
#include "solver/classic/wall_surface.hpp"
#include "solver/consistent/wall_distance.hpp"

using namespace mpsoil;
namespace fs = std::filesystem;

namespace {

const fs::path kSource = MPSOIL_SOURCE_DIR;

std::size_t fluid_of(const ParticleSetup& s, const std::string& body) {
  for (const auto& b : s.bodies)
    if (b.name == body) return b.fluid;
  ADD_FAILURE() << "no body " << body;
  return 0;
}

std::string error_of(const std::string& text, const std::string& name) {
  try {
    load_scenario_text(text, name);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char* kHeader = R"([simulation]
dimension = 3
particle_spacing = "3 mm"
end_time = "1 s"
gravity = [0, 0, 0]

[materials.soil]
density = 1600.0
)";

}  // namespace

TEST(MeshScenario, UctFromMeshesMatchesThePrimitiveUctWithinOnePercent) {
  // Same l0 (3 mm): the specimen cylinder from a 256-facet STL and from the
  // primitive; the plates (STL boxes) exactly as the primitive plates.
  for (const char* l0 : {"3 mm", "2 mm"}) {
    const std::vector<std::string> set = {std::string("simulation.particle_spacing=") + l0};
    const Scenario mesh = load_scenario_file(kSource / "examples/uct_from_stl/uct_from_stl.toml", set);
    const Scenario prim = load_scenario_file(kSource / "examples/uct_specimen_3d.toml", set);
    const ParticleSetup a = build_particles(mesh), b = build_particles(prim);
    const double na = static_cast<double>(fluid_of(a, "specimen")),
                 nb = static_cast<double>(fluid_of(b, "specimen"));
    EXPECT_GT(nb, 7000.0);
    EXPECT_LT(std::abs(na - nb), 0.01 * nb) << l0 << ": mesh " << na << ", primitive " << nb;
    for (std::size_t i = 1; i < 3; ++i) {
      EXPECT_EQ(a.bodies[i].wall, b.bodies[i].wall) << a.bodies[i].name;
      EXPECT_EQ(a.bodies[i].dummy, b.bodies[i].dummy) << a.bodies[i].name;
    }
    // The wall surfaces the plates stand for (pressure force) are those of the primitive boxes.
    const auto pa = wall_patches(mesh.bodies, 3, mesh.spacing, a.particles),
               pb = wall_patches(prim.bodies, 3, prim.spacing, b.particles);
    Vec3 sa{0, 0, 0}, sb{0, 0, 0};
    double la = 0, lb = 0;
    for (std::size_t i = 0; i < a.particles.size(); ++i)
      if (a.particles.body[i] == 2) sa = sa + pa[a.particles.id[i]], la += norm(pa[a.particles.id[i]]);
    for (std::size_t i = 0; i < b.particles.size(); ++i)
      if (b.particles.body[i] == 2) sb = sb + pb[b.particles.id[i]], lb += norm(pb[b.particles.id[i]]);
    EXPECT_NEAR(la, lb, 1e-9 * lb);
    for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(sa[k], sb[k], 1e-12);
  }
}

TEST(MeshScenario, PathIsRelativeToTheScenarioAndBodiesMix) {
  const fs::path dir = fs::path(MPSOIL_VERIFICATION_DIR).parent_path() / "test_mesh_scenario";
  fs::create_directories(dir / "parts");
  fs::copy_file(kSource / "tests/data/stl/inside_out_cube.stl", dir / "parts/cube.stl",
                fs::copy_options::overwrite_existing);
  const std::string text = std::string(kHeader) + R"(
[[bodies]]
name = "cube"
role = "fluid"
material = "soil"
shape = "mesh"
file = "parts/cube.stl"
unit = "cm"
scale = 0.5
rotation = [0, 0, 90]
translation = ["100 mm", 0, 0]

[[bodies]]
name = "floor"
role = "fixed_wall"
material = "soil"
shape = "box"
min = [-0.2, -0.2, -0.03]
max = [0.2, 0.2, 0.015]
)";
  const Scenario sc = load_scenario_text(text, (dir / "case.toml").string());
  const auto& m = *sc.bodies[0].mesh;
  // The cube [0, 10]^3 cm halved is [0, 5] cm; turned 90° about z it spans x in [-5, 0] cm, then shifted 10
  // cm.
  EXPECT_NEAR(m.lo[0], 0.05, 1e-12);
  EXPECT_NEAR(m.hi[0], 0.10, 1e-12);
  EXPECT_NEAR(m.lo[1], 0.0, 1e-12);
  EXPECT_NEAR(m.hi[2], 0.05, 1e-12);
  EXPECT_TRUE(m.check.reversed);
  const ParticleSetup s = build_particles(sc);
  // Lattice points in [50, 100) x [0, 50) x [0, 50) mm: 16 x 17 x 17; the floor (up to
  // z = 15 mm) removes the lowest 5 layers (z = 1.5 .. 13.5 mm).
  EXPECT_EQ(s.bodies[0].fluid + s.bodies[1].removed_fluid, 16u * 17u * 17u);
  EXPECT_EQ(s.bodies[1].removed_fluid, 16u * 17u * 5u);
  EXPECT_EQ(sc.resolved_json()["bodies"][0]["file"], "parts/cube.stl");
}

TEST(MeshScenario, MistakesNameTheFileLineAndKey) {
  const std::string name = (kSource / "tests/data/stl/case.toml").string();
  auto body = [](const std::string& keys) {
    return std::string(kHeader) +
           "\n[[bodies]]\nname = \"part\"\nrole = \"fluid\"\nmaterial = \"soil\"\nshape = \"mesh\"\n" + keys;
  };
  std::string e = error_of(body("file = \"open_cube.stl\"\nunit = \"mm\"\n"), name);
  EXPECT_NE(e.find("case.toml:15:8: body 'part': mesh file 'open_cube.stl'"), std::string::npos) << e;
  EXPECT_NE(e.find("allow_open_mesh = true"), std::string::npos) << e;
  EXPECT_EQ(error_of(body("file = \"open_cube.stl\"\nunit = \"mm\"\nallow_open_mesh = true\n"), name), "");
  e = error_of(body("file = \"open_cube.stl\"\n"), name);
  EXPECT_NE(e.find("'unit'"), std::string::npos) << e;
  e = error_of(body("file = \"inside_out_cube.stl\"\nunit = \"kg\"\n"), name);
  EXPECT_NE(e.find("case.toml:16:8: body 'part': unit = \"kg\" is not a length unit"), std::string::npos)
      << e;
  e = error_of(body("file = \"nowhere.stl\"\nunit = \"mm\"\n"), name);
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
  e = error_of(body("file = \"inside_out_cube.stl\"\nunit = \"mm\"\nradius = 1.0\n"), name);
  EXPECT_NE(e.find("'radius' is a key of shape"), std::string::npos) << e;
  std::string flat = body("file = \"inside_out_cube.stl\"\nunit = \"mm\"\n");
  flat.replace(flat.find("dimension = 3"), 13, "dimension = 2");
  flat.replace(flat.find("gravity = [0, 0, 0]"), 19, "gravity = [0, 0]");
  e = error_of(flat, name);
  EXPECT_NE(e.find("needs a 3-D scenario"), std::string::npos) << e;
}

TEST(MeshScenario, WallDistanceOfAMeshPlateIsThatOfTheBoxPlate) {
  // The consistent scheme's signed wall distance (Morris extension): across
  // the faces of the top plate a mesh plate and a box plate agree.
  const Scenario mesh = load_scenario_file(kSource / "examples/uct_from_stl/uct_from_stl.toml");
  const Scenario prim = load_scenario_file(kSource / "examples/uct_specimen_3d.toml");
  const auto distance = [](const Scenario& sc) {
    return WallDistance(sc.bodies, sc.dimension, sc.spacing, make_mps_constants(sc).r_max, domain_of(sc));
  };
  const WallDistance dm = distance(mesh), dp = distance(prim);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> xy(-0.039, 0.039), z(0.094, 0.116);
  const Vec3 offset{0, 0, -0.002};
  for (int i = 0; i < 500; ++i) {
    const Vec3 p{xy(rng), xy(rng), z(rng)};
    EXPECT_NEAR(dm(2, p, offset), dp(2, p, offset), 1e-12) << p[0] << " " << p[1] << " " << p[2];
  }
}

TEST(MeshScenario, MeshWallSurfaceIsThatOfThePrimitiveWall) {
  // The no-slip mirror needs each wall particle's depth and normal: the mesh
  // plates (STL boxes) give those of the primitive box plates, particle by
  // particle (matched by position: both sit on the one lattice).
  const Scenario mesh = load_scenario_file(kSource / "examples/uct_from_stl/uct_from_stl.toml");
  const Scenario prim = load_scenario_file(kSource / "examples/uct_specimen_3d.toml");
  const ParticleSetup a = build_particles(mesh), b = build_particles(prim);
  const auto sa = wall_surface_points(mesh.bodies, 3, mesh.spacing, domain_of(mesh), a.particles),
             sb = wall_surface_points(prim.bodies, 3, prim.spacing, domain_of(prim), b.particles);
  const auto key = [&](const ParticleSet& ps, std::size_t i) {
    std::array<long, 3> k{};
    for (std::size_t d = 0; d < 3; ++d) k[d] = std::lround(ps.position(i)[d] / mesh.spacing * 2.0);
    return k;
  };
  std::map<std::array<long, 3>, WallSurfacePoint> primitive;
  for (std::size_t i = 0; i < b.particles.size(); ++i)
    if (b.particles.role[i] != ParticleRole::Fluid) primitive[key(b.particles, i)] = sb[b.particles.id[i]];
  std::size_t walls = 0;
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    if (a.particles.role[i] == ParticleRole::Fluid) continue;
    ++walls;
    const auto it = primitive.find(key(a.particles, i));
    ASSERT_NE(it, primitive.end()) << "mesh wall particle " << i << " has no primitive twin";
    const WallSurfacePoint& p = sa[a.particles.id[i]];
    const WallSurfacePoint& q = it->second;
    ASSERT_NEAR(p.depth, q.depth, 1e-9) << "particle " << i;
    for (std::size_t k = 0; k < 3; ++k) ASSERT_NEAR(p.normal[k], q.normal[k], 1e-6) << "particle " << i;
  }
  EXPECT_EQ(walls, primitive.size());
  EXPECT_GT(walls, 1000u);
}
