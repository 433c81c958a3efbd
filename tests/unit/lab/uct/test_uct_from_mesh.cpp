// CAD import, UCT side (issue 6 item 5): the [uct] front end with its
// specimen and plates from the meshes of examples/uct_from_stl instead of the
// generated cylinders. At the same resolution the mesh UCT gives the q_u of
// the primitive one within 2 % and the specimen's particle count within 1 %;
// a mesh that does not fit [uct] diameter / height / plate_thickness (a
// mm/m mix-up, a wrong file) or a mesh in 2-D is refused, naming the key
// and both numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "lab/uct/uct_run.hpp"
#include "lab/uct/uct_spec.hpp"
#include "setup/particle_setup.hpp"

namespace mpsoil::uct {
namespace {

namespace fs = std::filesystem;

// A UCT file in the folder of the meshes, so that their paths are relative
// to it as in a user's file (the file itself is never read).
const std::string kSourceName =
    (fs::path(MPSOIL_SOURCE_DIR) / "examples/uct_from_stl/test_uct.toml").string();

// Coarse (l0 = 5 mm, 10 particles across the 50 mm specimen) but the whole
// paper test: 100 steps to 20 % strain.
const std::string kCoarse = R"([uct]
diameter = "50 mm"
height = "100 mm"
plate_thickness = "10 mm"
particle_spacing = "5 mm"
)";
const std::string kMeshes = R"(specimen_mesh = "specimen.stl"
bottom_plate_mesh = "bottom_plate.stl"
top_plate_mesh = "top_plate.stl"
)";

std::string error_of(const std::string& text, const std::vector<std::string>& set) {
  try {
    (void)load_uct_text(text, kSourceName, set);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}

void expect_error(const std::string& text, const std::vector<std::string>& set,
                  std::initializer_list<const char*> fragments) {
  const std::string what = error_of(text, set);
  for (const char* f : fragments)
    EXPECT_NE(what.find(f), std::string::npos) << "'" << f << "' not in: " << what;
}

TEST(UctFromMesh, MeshUctGivesThePrimitiveStrengthWithinTwoPercent) {
  // 5 mm divides the 100 mm height and the 10 mm plates; at 4.5 mm the
  // height rounds to 99 mm, and the top plate mesh (its face at 100 mm) is
  // moved onto the lattice as the generated plate is.
  for (const char* l0 : {"5 mm", "4.5 mm"}) {
    SCOPED_TRACE(l0);
    const std::vector<std::string> set = {std::string("uct.particle_spacing=") + l0};
    const UctCase prim = load_uct_text(kCoarse, kSourceName, set);
    const UctCase mesh = load_uct_text(kCoarse + kMeshes, kSourceName, set);
    ASSERT_EQ(mesh.scenario.bodies.size(), 3u);
    for (const auto& b : mesh.scenario.bodies) EXPECT_EQ(b.shape, ShapeKind::Mesh) << b.name;
    for (const auto& b : prim.scenario.bodies) EXPECT_EQ(b.shape, ShapeKind::Cylinder) << b.name;
    // The plates' soil faces where the generated plates' are; the plates
    // keep the generated wall settings and loading.
    EXPECT_NEAR(mesh.scenario.bodies[1].mesh->hi[2], 0.0, 1e-12);
    EXPECT_NEAR(mesh.scenario.bodies[2].mesh->lo[2], prim.spec.height, 1e-12);
    for (std::size_t i = 1; i < 3; ++i) {
      EXPECT_EQ(mesh.scenario.bodies[i].wall_layers, prim.scenario.bodies[i].wall_layers);
      EXPECT_EQ(mesh.scenario.bodies[i].dummy_layers, prim.scenario.bodies[i].dummy_layers);
      EXPECT_EQ(mesh.scenario.bodies[i].free_slip, prim.scenario.bodies[i].free_slip);
    }
    EXPECT_EQ(mesh.scenario.bodies[2].velocity, prim.scenario.bodies[2].velocity);

    const ParticleSetup pa = build_particles(prim.scenario), pb = build_particles(mesh.scenario);
    const double na = static_cast<double>(pa.bodies[0].fluid), nb = static_cast<double>(pb.bodies[0].fluid);
    EXPECT_GT(na, 500.0);
    EXPECT_LT(std::abs(nb - na), 0.01 * na) << "specimen particles: primitive " << na << ", mesh " << nb;

    const UctOutcome a = run_uct(prim, UctRunOptions{}), b = run_uct(mesh, UctRunOptions{});
    ASSERT_EQ(a.status, UctStatus::Completed) << a.message;
    ASSERT_EQ(b.status, UctStatus::Completed) << b.message;
    ASSERT_TRUE(a.strength && b.strength);
    EXPECT_GT(a.strength->qu, 10e3);  // a real strength, not noise
    EXPECT_LT(std::abs(b.strength->qu - a.strength->qu), 0.02 * a.strength->qu)
        << "q_u: primitive " << a.strength->qu << " Pa, mesh " << b.strength->qu << " Pa";
    std::printf(
        "l0 = %s: q_u primitive %.1f Pa at %.2f %%, mesh %.1f Pa at %.2f %% (%+.3f %%); specimen "
        "particles %zu / %zu; plate particles %zu + %zu / %zu + %zu\n",
        l0, a.strength->qu, 100 * a.strength->strain_at_qu, b.strength->qu, 100 * b.strength->strain_at_qu,
        100 * (b.strength->qu / a.strength->qu - 1), pa.bodies[0].fluid, pb.bodies[0].fluid,
        pa.bodies[1].total(), pa.bodies[2].total(), pb.bodies[1].total(), pb.bodies[2].total());
  }
}

TEST(UctFromMesh, OnlyTheGivenBodiesComeFromMeshes) {
  const UctCase c = load_uct_text(kCoarse + "specimen_mesh = \"specimen.stl\"\n", kSourceName, {});
  EXPECT_EQ(c.scenario.bodies[0].shape, ShapeKind::Mesh);
  EXPECT_EQ(c.scenario.bodies[1].shape, ShapeKind::Cylinder);
  EXPECT_EQ(c.scenario.bodies[2].shape, ShapeKind::Cylinder);
  EXPECT_EQ(c.spec.specimen_mesh, fs::path(kSourceName).parent_path() / "specimen.stl");
}

TEST(UctFromMesh, MeshThatDisagreesWithTheUctSizesIsRefused) {
  const std::string meshes = kCoarse + kMeshes;
  // The meshes are in mm: read as metres they are 1000 times too large, as micrometres 1000 times too small.
  expect_error(meshes, {"uct.mesh_unit=m"},
               {"specimen_mesh", "50000 x 50000 mm across", "diameter = 50 mm", "mesh_unit (now \"m\")"});
  expect_error(meshes, {"uct.mesh_unit=um"}, {"specimen_mesh", "0.05 x 0.05 mm across", "diameter = 50 mm"});
  expect_error(meshes, {"uct.diameter=40 mm"}, {"specimen_mesh", "50 x 50 mm across", "diameter = 40 mm"});
  expect_error(meshes, {"uct.height=80 mm"}, {"specimen_mesh", "100 mm high", "height = 80 mm"});
  // Within one particle spacing (5 mm) is accepted.
  EXPECT_NO_THROW((void)load_uct_text(meshes, kSourceName, {"uct.diameter=46 mm"}));
  expect_error(meshes, {"uct.plate_thickness=20 mm"},
               {"bottom_plate_mesh", "10 mm thick", "plate_thickness = 20 mm"});
  // A plate where the other one belongs, a specimen as a plate, a plate that does not cover the specimen.
  expect_error(kCoarse + "top_plate_mesh = \"bottom_plate.stl\"\n", {},
               {"top_plate_mesh", "bottom face is at z = -10 mm", "z = height = 100 mm"});
  expect_error(kCoarse + "bottom_plate_mesh = \"specimen.stl\"\n", {}, {"bottom_plate_mesh", "100 mm thick"});
  expect_error(
      kCoarse + "bottom_plate_mesh = \"bottom_plate.stl\"\n",
      {"uct.diameter=90 mm", "uct.plate_diameter=90 mm"},
      {"bottom_plate_mesh", "[-40, 40] x [-40, 40] mm does not cover the specimen", "diameter = 90 mm"});
}

TEST(UctFromMesh, BadMeshKeysAreRefusedNamingTheKey) {
  expect_error(kCoarse + "specimen_mesh = \"specimen.stl\"\n", {"uct.dimension=2"},
               {"specimen_mesh", "needs dimension = 3"});
  expect_error(kCoarse + "top_plate_mesh = \"no_such.stl\"\n", {}, {"top_plate_mesh", "no_such.stl"});
  expect_error(kCoarse + kMeshes, {"uct.mesh_unit=kg"}, {"mesh_unit", "not a length unit"});
}

}  // namespace
}  // namespace mpsoil::uct
