// Inlets and outlets (simulation/inflow.hpp): a 2-D jet from a nozzle in the
// left wall of a channel runs along its floor into an outlet at the far end.
// Checks the emitted mass flow against rho U (particles per layer) l0 and
// rho U d, the outflow against the inflow once the channel runs steady, the
// speed at which particles leave the nozzle, and a restart through a
// checkpoint (bit for bit). Bad input: tests/unit/scenario/test_scenario_loader.cpp.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "geometry/nozzle.hpp"
#include "scenario/loader.hpp"
#include "simulation/simulation.hpp"
#include "state/checkpoint.hpp"
#include "verification_record.hpp"

using namespace mpsoil;

namespace {

constexpr double kSpacing = 0.005;  // l0 [m]
constexpr double kSpeed = 1.0;      // U [m/s]
constexpr double kDiameter = 0.05;  // d [m]: 10 particles across
constexpr double kDensity = 1000.0;
constexpr double kEndTime = 1.2;     // [s]
constexpr double kSteadyFrom = 0.6;  // [s]: the jet reaches the outlet at about 0.3 s

// The nozzle's exit is the first fluid lattice column beside the left wall
// (x = l0/2), its lower edge on the floor.
const char* kJet = R"([simulation]
dimension = 2
particle_spacing = "5 mm"
end_time = "1.2 s"

[materials.water]
preset = "water"

[[bodies]]
name = "channel"
role = "fixed_wall"
material = "water"
shape = "box"
wall = "container"
open_faces = ["+y"]
min = [0.0, 0.0]
max = [0.4, 0.2]

[[inlets]]
name = "nozzle"
material = "water"
center = ["2.5 mm", "25 mm"]
direction = [2, 0]
diameter = "50 mm"
speed = "1 m/s"

[[outlets]]
name = "drain"
min = [0.3, -0.1]
max = [0.5, 0.3]
)";

struct Sample {
  double time;
  double emitted_mass, removed_mass;  // cumulative [kg/m]
  std::size_t fluid;
};

struct JetRun {
  std::size_t layer_size = 0;
  std::vector<Sample> samples;
  // Over every step from kSteadyFrom on: mean speed of the held particles
  // and mean downstream velocity of the free ones within 2 l0 past the buffer.
  double held_speed_sum = 0, released_u_sum = 0;
  std::size_t held_count = 0, released_count = 0;
  double held_speed_min = 1e300, held_speed_max = 0;
  double buffer_length = 0;
  std::uint32_t max_id = 0, next_id = 0;
  bool ids_unique = true;
  std::size_t new_particles = 0;
  std::uint64_t emitted = 0, removed = 0;
  // The deepest that any fluid particle was beyond the channel's wall
  // surfaces (x = 0, y = 0) at the end of any step [m]; 0: none crossed.
  double deepest_in_wall = 0;
};

// The jet under a scheme.
JetRun jet_run(const std::string& scheme) {
  JetRun r;
  const Scenario sc = load_scenario_text(kJet, "jet.toml", {"solver.scheme=" + scheme});
  r.buffer_length = sc.inlets[0].buffer_length;
  SimulationOptions opt;
  opt.observer = [&](const Simulation& sim) {
    const SimulationState& s = sim.state();
    const ParticleSet& ps = s.particles;
    r.samples.push_back({s.time, s.inlets[0].mass, s.outlets[0].mass, ps.count(ParticleRole::Fluid)});
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.role[i] == ParticleRole::Fluid)
        r.deepest_in_wall = std::max({r.deepest_in_wall, -ps.x[i], -ps.y[i]});
    if (s.time < kSteadyFrom) return true;
    const InletSpec& in = sc.inlets[0];
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (ps.role[i] != ParticleRole::Fluid) continue;
      if (ps.inlet_buffer[i] != 0) {
        const double speed = norm(ps.velocity(i));
        r.held_speed_sum += speed;
        r.held_speed_min = std::min(r.held_speed_min, speed);
        r.held_speed_max = std::max(r.held_speed_max, speed);
        ++r.held_count;
        continue;
      }
      const double downstream = dot(ps.position(i) - in.center, in.direction);
      const double across = std::abs(ps.y[i] - in.center[1]);
      if (downstream >= in.buffer_length && downstream < in.buffer_length + 2 * kSpacing &&
          across < 0.5 * in.diameter) {
        r.released_u_sum += dot(ps.velocity(i), in.direction);
        ++r.released_count;
      }
    }
    return true;
  };
  Simulation sim(sc, std::move(opt));
  r.layer_size = sim.inflow().layer_size(0);
  sim.run();
  const ParticleSet& ps = sim.state().particles;
  std::vector<std::uint32_t> ids(ps.id.begin(), ps.id.end());
  std::sort(ids.begin(), ids.end());
  r.ids_unique = std::adjacent_find(ids.begin(), ids.end()) == ids.end();
  r.max_id = ids.empty() ? 0 : ids.back();
  r.next_id = sim.state().next_id;
  // The tallies against the particles themselves: every emitted particle
  // (a new id) is in the set or was removed by the outlet.
  const auto setup_size = static_cast<std::uint32_t>(sim.setup().particles.size());
  r.new_particles = static_cast<std::size_t>(
      std::count_if(ps.id.begin(), ps.id.end(), [&](std::uint32_t id) { return id >= setup_size; }));
  r.emitted = sim.state().inlets[0].particles;
  r.removed = sim.state().outlets[0].particles;
  return r;
}

// The record of a scheme: the classic records keep their names.
std::string record_name(const std::string& base, const std::string& scheme) {
  return scheme == "classic" ? base : base + "_" + scheme;
}
std::string scheme_title(const std::string& scheme) { return scheme == "classic" ? "" : " (" + scheme + " scheme)"; }
std::string scheme_note(const std::string& scheme) { return fmt::format(" [solver] scheme = \"{}\".", scheme); }

class InflowScheme : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST(NozzleLattice, ExitHoldsTheLatticePointsAcrossTheDiameter) {
  // 2-D: round(d / l0) points, centred, l0 apart, across the direction.
  const auto line = exit_offsets({0.0, 1.0, 0.0}, 0.05, kSpacing, 2);
  ASSERT_EQ(line.size(), 10u);
  EXPECT_NEAR(line.front()[0], 0.0225, 1e-15);
  EXPECT_NEAR(line.back()[0], -0.0225, 1e-15);
  for (const Vec3& q : line) EXPECT_EQ(q[1], 0.0);
  // A width that is no multiple of l0 is rounded to the nearest: within l0/2.
  EXPECT_EQ(exit_offsets({1.0, 0.0, 0.0}, 0.052, kSpacing, 2).size(), 10u);
  EXPECT_EQ(exit_offsets({1.0, 0.0, 0.0}, 0.053, kSpacing, 2).size(), 11u);
  // 3-D: the square-lattice points within the disc, in its plane; their
  // area N l0^2 approaches pi d^2 / 4.
  const Vec3 dir{0.0, 0.6, 0.8};
  const auto disc = exit_offsets(dir, 0.1, kSpacing, 3);
  const double area = static_cast<double>(disc.size()) * kSpacing * kSpacing;
  const double exact = std::numbers::pi * 0.1 * 0.1 / 4;
  EXPECT_NEAR(area / exact, 1.0, 0.02) << disc.size() << " points";
  for (const Vec3& q : disc) {
    EXPECT_NEAR(dot(q, dir), 0.0, 1e-15);
    EXPECT_LE(norm(q), 0.05 + 1e-12);
  }
}

// EmittedMassFlowIsRhoUTimesTheLayerWidth
void check_emitted_mass_flow(const JetRun& r, const std::string& scheme) {
  ASSERT_FALSE(r.samples.empty());
  const Sample& last = r.samples.back();
  ASSERT_NEAR(last.time, kEndTime, 1e-9);
  const double measured = last.emitted_mass / last.time;  // averaged over the run [kg/(s m)]
  const double layer_width = static_cast<double>(r.layer_size) * kSpacing;
  const double expected = kDensity * kSpeed * layer_width;
  const double nominal = kDensity * kSpeed * kDiameter;
  const double error = measured / expected - 1.0;
  const double error_nominal = measured / nominal - 1.0;
  // The lattice rounds the width to whole particles: |N l0 - d| <= l0/2.
  const double tolerance_nominal = 0.01 + 0.5 * kSpacing / kDiameter;
  const bool passed = std::abs(error) <= 0.01 && std::abs(error_nominal) <= tolerance_nominal;
  mpsoil::testing::record_verification(
      record_name("inflow_mass_flow", scheme),
      {{"title", "Velocity inlet: emitted mass flow of a 2-D nozzle" + scheme_title(scheme)},
       {"quantity", "mass emitted over the run / run time"},
       {"measured", fmt::format("{:.6g} kg/(s m)", measured)},
       {"exact", fmt::format("rho U N l0 = {:.6g} kg/(s m) (N = {} per layer); rho U d = {:.6g}", expected,
                             r.layer_size, nominal)},
       {"error", fmt::format("{:+.3f} % against rho U N l0, {:+.3f} % against rho U d", 100 * error,
                             100 * error_nominal)},
       {"tolerance", fmt::format("1 % against rho U N l0; {:.1f} % (1 % + l0/(2d)) against rho U d",
                                 100 * tolerance_nominal)},
       {"passed", passed},
       {"notes",
        fmt::format(
            "tests/verification/test_inflow.cpp: water jet, d = {} mm, U = {} m/s, l0 = {} mm, {} s along "
            "the floor of a 0.4 m channel into an outlet at x >= 0.3 m. A layer appears when its "
            "centre reaches the exit, so the count follows the emitted length without bias; the "
            "error of the run average is at most half a layer over the run. Deepest that a fluid particle "
            "was beyond a wall surface at the end of a step: {:.3g} l0.",
            1000 * kDiameter, kSpeed, 1000 * kSpacing, kEndTime, r.deepest_in_wall / kSpacing) +
            scheme_note(scheme)}});
  EXPECT_LE(std::abs(error), 0.01) << measured << " vs " << expected;
  EXPECT_LE(std::abs(error_nominal), tolerance_nominal) << measured << " vs " << nominal;
  EXPECT_TRUE(r.ids_unique);
  EXPECT_LT(r.max_id, r.next_id);
  // The front hits the floor at 1 m/s; before solver/consistent/wall_guard.hpp
  // it went 0.96 l0 into the floor under the consistent scheme.
  EXPECT_EQ(r.deepest_in_wall, 0.0) << "a fluid particle crossed a wall surface";
  EXPECT_EQ(r.new_particles + r.removed, r.emitted);
}

// OutflowMatchesInflowInSteadyState
void check_outflow_balance(const JetRun& r, const std::string& scheme) {
  auto at = [&](double t) {
    return *std::lower_bound(r.samples.begin(), r.samples.end(), t,
                             [](const Sample& s, double x) { return s.time < x - 1e-12; });
  };
  const Sample a = at(kSteadyFrom), b = r.samples.back();
  const double window = b.time - a.time;
  const double inflow = (b.emitted_mass - a.emitted_mass) / window;
  const double outflow = (b.removed_mass - a.removed_mass) / window;
  const double error = outflow / inflow - 1.0;
  std::size_t lo = SIZE_MAX, hi = 0;
  for (const Sample& s : r.samples)
    if (s.time >= kSteadyFrom) {
      lo = std::min(lo, s.fluid);
      hi = std::max(hi, s.fluid);
    }
  const double spread = static_cast<double>(hi - lo) / static_cast<double>(hi);
  // Measured -0.8 % and 3.3 % (2 threads, l0 = 5 mm).
  const double tolerance = 0.03, spread_tolerance = 0.08;
  const bool passed = std::abs(error) <= tolerance && spread <= spread_tolerance;
  mpsoil::testing::record_verification(
      record_name("inflow_outflow_balance", scheme),
      {{"title", "Outlet: outflow against inflow of the 2-D channel jet in steady state" + scheme_title(scheme)},
       {"quantity", fmt::format("outlet mass flow over t = {} .. {} s", kSteadyFrom, kEndTime)},
       {"measured", fmt::format("{:.6g} kg/(s m); fluid particles {} .. {}", outflow, lo, hi)},
       {"reference", fmt::format("inlet mass flow over the same window {:.6g} kg/(s m)", inflow)},
       {"error", fmt::format("{:+.2f} %; particle count spread {:.2f} %", 100 * error, 100 * spread)},
       {"tolerance",
        fmt::format("{:.0f} % on the flow, {:.0f} % on the count", 100 * tolerance, 100 * spread_tolerance)},
       {"passed", passed},
       {"notes",
        std::string("tests/verification/test_inflow.cpp, the run of inflow_mass_flow. The fluid in the channel "
                    "still changes a little (the film on the floor thins as it runs), which the difference "
                    "holds.") +
            scheme_note(scheme)}});
  EXPECT_LE(std::abs(error), tolerance) << "outflow " << outflow << ", inflow " << inflow;
  EXPECT_LE(spread, spread_tolerance) << lo << " .. " << hi;
}

// ParticlesLeaveTheNozzleAtTheSetSpeed
void check_exit_speed(const JetRun& r, const std::string& scheme) {
  ASSERT_GT(r.held_count, 0u);
  ASSERT_GT(r.released_count, 0u);
  const double held = r.held_speed_sum / static_cast<double>(r.held_count);
  const double released = r.released_u_sum / static_cast<double>(r.released_count);
  const double error = held / kSpeed - 1.0, error_released = released / kSpeed - 1.0;
  // Measured -1.4 %: the pressure in front barely slows the jet as it is released.
  const double tolerance_released = 0.05;
  const bool passed = std::abs(error) <= 0.01 && std::abs(error_released) <= tolerance_released;
  mpsoil::testing::record_verification(
      record_name("inflow_exit_speed", scheme),
      {{"title", "Velocity inlet: speed of the emitted particles" + scheme_title(scheme)},
       {"quantity",
        "mean speed of the held (buffer) particles; mean downstream velocity within 2 l0 past the buffer"},
       {"measured", fmt::format("held {:.6g} m/s (min {:.6g}, max {:.6g}); released {:.4g} m/s", held,
                                r.held_speed_min, r.held_speed_max, released)},
       {"exact", fmt::format("U = {} m/s", kSpeed)},
       {"error", fmt::format("held {:+.3g} %, released {:+.2f} %", 100 * error, 100 * error_released)},
       {"tolerance", fmt::format("held 1 %, released {:.0f} %", 100 * tolerance_released)},
       {"passed", passed},
       {"notes",
        fmt::format(
            "tests/verification/test_inflow.cpp, the run of inflow_mass_flow, every step from t = {} s; "
            "buffer length {:.3g} l0. The held particles move at U by construction; the released "
            "ones show whether the pressure in front slows the jet as it leaves the buffer.",
            kSteadyFrom, r.buffer_length / kSpacing) +
            scheme_note(scheme)}});
  EXPECT_LE(std::abs(error), 0.01) << held;
  EXPECT_LE(std::abs(error_released), tolerance_released) << released;
}

// One run per scheme for the three checks (ctest runs each test in a process
// of its own, so separate tests would repeat the run).
TEST_P(InflowScheme, ChannelJetMassFlowOutflowAndExitSpeed) {
  const std::string scheme = GetParam();
  const JetRun r = jet_run(scheme);
  check_emitted_mass_flow(r, scheme);
  check_outflow_balance(r, scheme);
  check_exit_speed(r, scheme);
}

// With the outlet close to the nozzle, particles are emitted and removed
// both before and after the checkpoint.
TEST_P(InflowScheme, ResumedRunContinuesBitForBit) {
  const Scenario sc =
      load_scenario_text(kJet, "jet.toml", {"outlets.drain.min=[0.04, -0.1]", "solver.scheme=" + GetParam()});
  Simulation whole(sc, {});
  for (int k = 0; k < 60; ++k) whole.step();
  ASSERT_GT(whole.state().outlets[0].particles, 0u)
      << "the outlet must have removed particles by the checkpoint";
  const Checkpoint c = decode_checkpoint(encode_checkpoint({}, whole.state(), {}), "memory");
  Simulation resumed(sc, SimulationOptions{.resume_from = &c.state});
  const std::uint64_t removed_before = c.state.outlets[0].particles,
                      emitted_before = c.state.inlets[0].particles;
  for (int k = 0; k < 60; ++k) {
    whole.step();
    resumed.step();
  }
  EXPECT_GT(whole.state().outlets[0].particles, removed_before);
  EXPECT_GT(whole.state().inlets[0].particles, emitted_before);
  const SimulationState &sa = whole.state(), &sb = resumed.state();
  const ParticleSet &a = sa.particles, &b = sb.particles;
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(sa.time, sb.time);
  EXPECT_EQ(sa.next_id, sb.next_id);
  EXPECT_EQ(sa.inlets[0].emitted_length, sb.inlets[0].emitted_length);
  EXPECT_EQ(sa.inlets[0].particles, sb.inlets[0].particles);
  EXPECT_EQ(sa.outlets[0].particles, sb.outlets[0].particles);
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a.id[i] != b.id[i] || a.x[i] != b.x[i] || a.y[i] != b.y[i] || a.vx[i] != b.vx[i] ||
        a.vy[i] != b.vy[i] || a.pressure[i] != b.pressure[i] || a.inlet_buffer[i] != b.inlet_buffer[i])
      ++differing;
  EXPECT_EQ(differing, 0u) << "of " << a.size() << " particles";
}

INSTANTIATE_TEST_SUITE_P(Schemes, InflowScheme, ::testing::Values("classic", "consistent"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

// The same code in 3-D: a round nozzle pointing down into a box with an
// outlet on its floor. Few steps; checks the counts and ids only.
TEST(Inflow, RoundNozzleIn3DEmitsWholeLayers) {
  const Scenario sc = load_scenario_text(R"([simulation]
dimension = 3
particle_spacing = "10 mm"
end_time = "1 s"

[materials.water]
preset = "water"

[[bodies]]
name = "box"
role = "fixed_wall"
material = "water"
shape = "box"
wall = "container"
open_faces = ["+z"]
min = [0.0, 0.0, 0.0]
max = [0.2, 0.2, 0.2]

[[inlets]]
name = "tap"
material = "water"
center = [0.1, 0.1, 0.15]
direction = [0, 0, -1]
diameter = "100 mm"
speed = "0.5 m/s"
start_time = "0.01 s"
end_time = "0.1 s"

[[outlets]]
name = "floor"
min = [0.0, 0.0, 0.0]
max = [0.2, 0.2, 0.03]
)",
                                         "tap.toml");
  Simulation sim(sc, {});
  const std::size_t layer = sim.inflow().layer_size(0);
  // 80 points of the square lattice lie within a disc 10 l0 across: 1.9 % over pi d^2 / 4.
  EXPECT_NEAR(static_cast<double>(layer) * 1e-4 / (std::numbers::pi * 0.1 * 0.1 / 4), 1.0, 0.02) << layer;
  const std::size_t fixed = sim.state().particles.size();
  for (int k = 0; k < 40; ++k) sim.step();
  const SimulationState& s = sim.state();
  ASSERT_GT(s.time, 0.1) << "the run must pass the inlet's end_time";
  ASSERT_GT(s.inlets[0].layers, 2u);
  EXPECT_EQ(s.inlets[0].particles, s.inlets[0].layers * layer);
  // Layers appear at L = (k + 1/2) l0 of emitted length L = U (t - start),
  // and the inlet is open from 0.01 to 0.1 s.
  const double length = 0.5 * (0.1 - 0.01);
  EXPECT_NEAR(s.inlets[0].emitted_length, length, 1e-12);
  EXPECT_EQ(s.inlets[0].layers, static_cast<std::uint64_t>(std::floor(length / 0.01 + 0.5)));
  EXPECT_EQ(s.particles.size(), fixed + s.inlets[0].particles - s.outlets[0].particles);
  EXPECT_EQ(s.next_id, fixed + s.inlets[0].particles);
  EXPECT_EQ(std::count_if(s.particles.inlet_buffer.begin(), s.particles.inlet_buffer.end(),
                          [](std::uint16_t b) { return b != 0; }),
            0)
      << "a closed inlet holds nothing";
}

// A speed table: the inlet ramps from rest to U over 0.1 s. The emitted
// length is the exact integral of the piecewise-linear speed, and the
// layers follow it.
TEST(Inflow, SpeedTableIsIntegratedExactly) {
  std::string text = kJet;
  text.replace(text.find("speed = \"1 m/s\""), std::string("speed = \"1 m/s\"").size(),
               "speed_table = [[0, 0], [\"0.1 s\", \"1 m/s\"]]");
  const Scenario sc = load_scenario_text(text, "ramp.toml");
  ASSERT_EQ(sc.inlets[0].speed_table.size(), 2u);
  Simulation sim(sc, {});
  while (sim.state().time < 0.2) sim.step();
  const double t = sim.state().time;
  const double exact = t <= 0.1 ? 5.0 * t * t : 0.05 + (t - 0.1);  // integral of min(10 t, 1)
  const InletState& in = sim.state().inlets[0];
  EXPECT_NEAR(in.emitted_length, exact, 1e-12);
  EXPECT_EQ(in.layers, static_cast<std::uint64_t>(std::floor(in.emitted_length / kSpacing + 0.5)));
  EXPECT_EQ(in.particles, in.layers * sim.inflow().layer_size(0));
  const ParticleSet& ps = sim.state().particles;
  std::size_t held = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.inlet_buffer[i] != 0) {
      ++held;
      EXPECT_NEAR(ps.vx[i], 1.0, 1e-12) << "past the ramp the held particles move at U";
    }
  EXPECT_GT(held, 0u);
}
