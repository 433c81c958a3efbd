#include <gtest/gtest.h>

#include "scenario/loader.hpp"
#include "setup/particle_setup.hpp"
#include "solver/classic/wall_patches.hpp"

using namespace mpsoil;

namespace {
const char* kTank = R"(
[simulation]
dimension = 2
particle_spacing = 0.01
end_time = 1
[materials.water]
preset = "water"
[[bodies]]
name = "tank"
role = "fixed_wall"
material = "water"
shape = "box"
wall = "container"
open_faces = ["+y"]
min = [0.0, 0.0]
max = [0.2, 0.5]
[[bodies]]
name = "plate"
role = "fixed_wall"
material = "water"
shape = "box"
min = [0.05, 0.2]
max = [0.15, 0.23]
)";
}  // namespace

// The wetted area a wall stands for is exact on the lattice: each face of
// width W gets W / l0 patches of l0, with the normal into the fluid.
TEST(WallPatches, FacesOfContainersAndPlatesHaveTheirExactArea) {
  const Scenario sc = load_scenario_text(kTank, "tank.toml");
  const ParticleSetup setup = build_particles(sc);
  const auto patches = wall_patches(sc.bodies, sc.dimension, sc.spacing, setup.particles);
  Vec3 bottom{0, 0, 0}, left{0, 0, 0}, right{0, 0, 0}, plate_up{0, 0, 0}, plate_down{0, 0, 0},
      plate_side{0, 0, 0};
  const ParticleSet& ps = setup.particles;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const Vec3& an = patches[ps.id[i]];
    if (ps.body[i] == 0) {
      if (ps.y[i] < 0) bottom = bottom + an;
      if (ps.x[i] < 0) left = left + an;
      if (ps.x[i] > 0.2) right = right + an;
    } else {
      plate_up[1] += std::max(an[1], 0.0);
      plate_down[1] += std::min(an[1], 0.0);
      plate_side[0] += std::abs(an[0]);
    }
  }
  EXPECT_NEAR(bottom[1], 0.2, 1e-12);  // normal +y, into the tank
  EXPECT_NEAR(bottom[0], 0.0, 1e-12);
  EXPECT_NEAR(left[0], 0.5, 1e-12);
  EXPECT_NEAR(right[0], -0.5, 1e-12);
  EXPECT_NEAR(plate_up[1], 0.1, 1e-12);
  EXPECT_NEAR(plate_down[1], -0.1, 1e-12);
  EXPECT_NEAR(plate_side[0], 2 * 0.03, 1e-12);
}
