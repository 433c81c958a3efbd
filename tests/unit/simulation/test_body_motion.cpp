// Prescribed wall motion (simulation/body_motion.hpp): the velocity table is
// linear between rows and held outside them, the displacement is its exact
// integral, and a table that does not go forward in time is refused by the
// loader before any run, naming the file, line and key.
#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"
#include "scenario/loader.hpp"
#include "simulation/body_motion.hpp"
#include "simulation/simulation.hpp"

using namespace mpsoil;

namespace {

// A lid (moving wall) over a layer of water, with the lid's motion given
// by `motion` (the text after "motion = ").
std::string lid_scenario(const std::string& motion_line) {
  return R"([simulation]
dimension = 2
particle_spacing = "10 mm"
end_time = "0.02 s"
gravity = [0, 0]

[materials.water]
preset = "water"

[[bodies]]
name = "water"
role = "fluid"
material = "water"
shape = "box"
min = [0.0, 0.0]
max = [0.2, 0.1]

[[bodies]]
name = "lid"
role = "moving_wall"
material = "water"
shape = "box"
min = [0.0, 0.1]
max = [0.2, 0.14]
)" + motion_line +
         "\n";
}

std::string error_of(const std::string& text) {
  try {
    load_scenario_text(text, "lid.toml", {});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expect_contains(const std::string& msg, const std::string& part) {
  EXPECT_NE(msg.find(part), std::string::npos) << "message: " << msg << "\nexpected to contain: " << part;
}

BodySpec table_body(std::vector<VelocityKnot> knots) {
  BodySpec b;
  b.role = BodyRole::MovingWall;
  b.motion = std::move(knots);
  return b;
}

}  // namespace

TEST(BodyMotion, TableIsLinearBetweenRowsAndHeldOutside) {
  const BodySpec b = table_body({{1.0, {0.0, 0.0, 0}}, {3.0, {2.0, -1.0, 0}}, {4.0, {2.0, 1.0, 0}}});
  EXPECT_EQ(body_velocity(b, 0.0), (Vec3{0, 0, 0}));  // before the first row: the first row's value
  EXPECT_EQ(body_velocity(b, 1.0), (Vec3{0, 0, 0}));
  EXPECT_EQ(body_velocity(b, 2.0), (Vec3{1.0, -0.5, 0}));
  EXPECT_EQ(body_velocity(b, 3.0), (Vec3{2.0, -1.0, 0}));
  EXPECT_EQ(body_velocity(b, 3.25), (Vec3{2.0, -0.5, 0}));
  EXPECT_EQ(body_velocity(b, 4.0), (Vec3{2.0, 1.0, 0}));
  EXPECT_EQ(body_velocity(b, 10.0), (Vec3{2.0, 1.0, 0}));  // after the last row: held
}

TEST(BodyMotion, DisplacementIsTheExactIntegral) {
  const BodySpec b = table_body({{1.0, {0.0, 0.0, 0}}, {3.0, {2.0, -1.0, 0}}, {4.0, {2.0, 1.0, 0}}});
  // 0..1: at rest; 1..3: ramp, area 2 (x) and -1 (y); 3..4: x 2, y 0; 4..6: x 4, y 2.
  const Vec3 d = body_displacement(b, 0.0, 6.0);
  EXPECT_NEAR(d[0], 2.0 + 2.0 + 4.0, 1e-14);
  EXPECT_NEAR(d[1], -1.0 + 0.0 + 2.0, 1e-14);
  // Inside one piece: from 2 to 3.5, x: (1+2)/2*1 + 2*0.5 = 2.5; y: (-0.5-1)/2*1 + (-1+0)/2*0.5 = -1.
  const Vec3 p = body_displacement(b, 2.0, 3.5);
  EXPECT_NEAR(p[0], 2.5, 1e-14);
  EXPECT_NEAR(p[1], -1.0, 1e-14);
  // Additive over any split, so walls land where the table says whatever the steps.
  const Vec3 a = body_displacement(b, 0.3, 2.7) + body_displacement(b, 2.7, 5.1);
  const Vec3 whole = body_displacement(b, 0.3, 5.1);
  EXPECT_NEAR(a[0], whole[0], 1e-14);
  EXPECT_NEAR(a[1], whole[1], 1e-14);
}

TEST(BodyMotion, ConstantVelocityAndFixedBodies) {
  BodySpec moving;
  moving.role = BodyRole::MovingWall;
  moving.velocity = {0.5, 0, 0};
  EXPECT_EQ(body_velocity(moving, 7.0), (Vec3{0.5, 0, 0}));
  EXPECT_NEAR(body_displacement(moving, 1.0, 3.0)[0], 1.0, 1e-15);
  BodySpec fixed;
  fixed.role = BodyRole::FixedWall;
  EXPECT_EQ(body_velocity(fixed, 1.0), (Vec3{0, 0, 0}));
}

TEST(BodyMotion, LoaderReadsTheTableWithUnits) {
  const Scenario sc = load_scenario_text(
      lid_scenario(R"(motion = [[0, 0, 0], ["10 ms", "1 mm/s", 0], ["0.5 min", 0.002, "-1 cm/s"]])"),
      "lid.toml", {});
  const auto& m = sc.bodies[1].motion;
  ASSERT_EQ(m.size(), 3u);
  EXPECT_DOUBLE_EQ(m[1].time, 0.01);
  EXPECT_DOUBLE_EQ(m[1].velocity[0], 1e-3);
  EXPECT_DOUBLE_EQ(m[2].time, 30.0);
  EXPECT_DOUBLE_EQ(m[2].velocity[0], 0.002);
  EXPECT_DOUBLE_EQ(m[2].velocity[1], -0.01);
  EXPECT_EQ(sc.resolved_json()["bodies"][1]["motion"].size(), 3u);
}

TEST(BodyMotion, NonMonotonicTableIsRejectedWithFileLineAndKey) {
  const std::string msg = error_of(lid_scenario("motion = [[0, 0, 0], [2.0, 0.1, 0], [1.0, 0.2, 0]]"));
  expect_contains(msg, "lid.toml:");
  expect_contains(msg, "body 'lid' motion (row 3)");
  expect_contains(msg, "does not come after the time 2 s of row 2");
  expect_contains(msg, "increase strictly");
  // The line is the one of the table (the 25th of the file).
  expect_contains(msg, "lid.toml:25");
  // A repeated time is not an increase either (the velocity would jump).
  expect_contains(error_of(lid_scenario("motion = [[0, 0, 0], [0, 0.1, 0]]")), "increase strictly");
}

TEST(BodyMotion, MalformedTablesAreRejected) {
  expect_contains(error_of(lid_scenario("motion = [[0, 0]]")), "expected a row of 3 numbers [t, v_x, v_y]");
  expect_contains(error_of(lid_scenario("motion = []")), "non-empty array");
  expect_contains(error_of(lid_scenario("motion = [[-1, 0, 0]]")), "out of range");
  expect_contains(error_of(lid_scenario(R"(motion = [[0, "1 m", 0]])")), "motion (row 1)");
  expect_contains(error_of(lid_scenario("velocity = [0.1, 0]\nmotion = [[0, 0, 0]]")), "not both");
  std::string fixed = lid_scenario("motion = [[0, 0, 0]]");
  fixed.replace(fixed.find("\"moving_wall\""), 13, "\"fixed_wall\"");
  expect_contains(error_of(fixed), "prescribes the velocity of a moving_wall");
}

TEST(BodyMotion, SimulationMovesTheLidByTheTable) {
  // Ramp to 0.1 m/s over 10 ms, then held: after 20 ms the lid has moved
  // 0.5 mm (ramp) + 1 mm (held) and moves at 0.1 m/s. Steps of at most
  // 1.5 ms do not land on the 10 ms row: the integral must not care.
  const Scenario sc = load_scenario_text(lid_scenario("motion = [[0, 0, 0], [0.01, 0.1, 0]]"), "lid.toml",
                                         {"time_step.dt_max=0.0015"});
  Simulation sim(sc, {});
  while (sim.state().time < sc.end_time - 1e-12) sim.step();
  EXPECT_NEAR(sim.state().body_displacement[1][0], 0.0015, 1e-12);
  EXPECT_NEAR(sim.state().body_displacement[1][1], 0.0, 1e-15);
  const ParticleSet& ps = sim.state().particles;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.body[i] == 1) {
      EXPECT_DOUBLE_EQ(ps.vx[i], 0.1);
    }
}
