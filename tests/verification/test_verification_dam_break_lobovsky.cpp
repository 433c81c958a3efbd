// Verification: the 2-D dam break of Lobovsky et al. (2014), a water column
// H = 0.3 m high and 2H long released on the dry floor of a tank 1.61 m
// long, against the time their far-wall pressure sensor (3 mm above the
// floor) saw the surge arrive. Their gate was pulled up fast enough to count
// as an instantaneous release, so this checks the surge's speed with a
// release close to the simulated one, where Martin & Moyce's (dam_break_2d)
// cannot. Dimensionless time T = t sqrt(g / H), as they plot it.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "dam_break_fluid.hpp"
#include "scenario/loader.hpp"
#include "simulation/simulation.hpp"
#include "verification_record.hpp"

using namespace mpsoil;

namespace {

// The arrival in the experiment: the bracket [T_before, T_after] around the
// rise of sensor 1's record (tests/data/lobovsky_2014_sensor1.csv), the last
// sample under 0.05 rho g H and the first at or above it.
std::array<double, 2> sensor_rise() {
  std::ifstream in(MPSOIL_SOURCE_DIR "/tests/data/lobovsky_2014_sensor1.csv");
  std::string line;
  double before = NAN;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("T,", 0) == 0) continue;
    const auto comma = line.find(',');
    const double T = std::stod(line.substr(0, comma)), p = std::stod(line.substr(comma + 1));
    if (p >= 0.05) return {before, T};
    before = T;
  }
  return {NAN, NAN};
}

struct SurgeRun {
  double l0 = 0.0, H = 0.0, tank_length = 0.0, tank_height = 0.0;
  std::vector<double> T, front;  // the front in units of H
  double arrival = NAN;          // T when the front reaches the far wall
  double face_crossing = NAN;    // T when the front itself first reaches the wall's face
  std::size_t lost = 0;          // fluid particles lost
};

// The first time the front reaches `level`, interpolated linearly between
// the steps around it; NaN if it never does.
double crossing(const std::vector<double>& ts, const std::vector<double>& fronts, double level) {
  for (std::size_t k = 1; k < ts.size(); ++k)
    if (fronts[k] >= level)
      return ts[k - 1] + (ts[k] - ts[k - 1]) * (level - fronts[k - 1]) / (fronts[k] - fronts[k - 1]);
  return NAN;
}

// One run of the example at particle size l0 until its end time. The
// arrival: the front's approach (measure_fluid) over the two spacings before
// the far wall, extrapolated to the wall's face, t(L - l0) + [t(L - l0) -
// t(L - 2 l0)]. Within the last spacing the wall particles' pressure slows
// the leading particle before it touches (a reach of the particle size, not
// of the flow), so the front's own crossing of the face comes later by an
// amount that depends on l0.
SurgeRun run_surge(const std::string& spacing, std::vector<std::string> overrides) {
  overrides.push_back("simulation.particle_spacing=" + spacing);
  const Scenario sc = load_scenario_file(MPSOIL_SOURCE_DIR "/examples/dam_break_lobovsky_2d.toml", overrides);
  SurgeRun run;
  run.l0 = sc.spacing;
  run.H = sc.bodies.at(0).max[1];
  run.tank_length = sc.bodies.at(1).max[0];
  run.tank_height = sc.bodies.at(1).max[1];
  const double H = run.H, t_scale = std::sqrt(9.81 / H);
  Simulation sim(sc, {});
  const std::size_t fluid0 = sim.state().particles.count(ParticleRole::Fluid);
  run.T.push_back(0.0);
  run.front.push_back(mpsoil::testing::measure_fluid(sim.state().particles, 2, run.l0, 1.0).front / H);
  while (sim.state().time < sc.end_time - 1e-12) {
    sim.step();
    run.T.push_back(sim.state().time * t_scale);
    run.front.push_back(mpsoil::testing::measure_fluid(sim.state().particles, 2, run.l0, 1.0).front / H);
  }
  const double one_off = crossing(run.T, run.front, (run.tank_length - run.l0) / H),
               two_off = crossing(run.T, run.front, (run.tank_length - 2 * run.l0) / H);
  run.arrival = 2 * one_off - two_off;
  run.face_crossing = crossing(run.T, run.front, run.tank_length / H);
  run.lost = fluid0 - sim.state().particles.count(ParticleRole::Fluid);
  return run;
}

}  // namespace

namespace {

// The arrival at l0 = H/20 and H/30 under one scheme; records named
// base + suffix, titles ending in `variant`.
void surge_arrival(const std::vector<std::string>& overrides, const std::string& suffix,
                   const std::string& variant) {
  const std::array<double, 2> rise = sensor_rise();
  ASSERT_TRUE(std::isfinite(rise[0]) && std::isfinite(rise[1]));
  const double expected = 0.5 * (rise[0] + rise[1]), half_width = 0.5 * (rise[1] - rise[0]);
  // H/20 and the example's H/30.
  const SurgeRun coarse = run_surge("15mm", overrides), fine = run_surge("10mm", overrides);
  ASSERT_TRUE(std::isfinite(coarse.arrival) && std::isfinite(fine.arrival));
  const double error = fine.arrival / expected - 1.0, tol = 0.05;

  const std::filesystem::path dir = MPSOIL_VERIFICATION_DIR;
  std::filesystem::create_directories(dir);
  {
    std::ofstream csv(dir / ("dam_break_lobovsky_2d" + suffix + "_front.csv"));
    csv << "T,x_front_over_H\n";
    for (std::size_t k = 0; k < fine.T.size(); ++k)
      csv << fmt::format("{:.6g},{:.6g}\n", fine.T[k], fine.front[k]);
  }
  nlohmann::json table = nlohmann::json::array();
  for (const SurgeRun* run : {&coarse, &fine})
    table.push_back(
        {{"l0", fmt::format("H/{:.0f}", run->H / run->l0)},
         {"arrival T", run->arrival},
         {"relative error", run->arrival / expected - 1.0},
         {"front at the face T", run->face_crossing},
         {"against the sensor's bracket",
          run->arrival < rise[0] ? "before it" : (run->arrival > rise[1] ? "after it" : "inside")}});
  const double wall = fine.tank_length / fine.H;
  mpsoil::testing::record_verification(
      "dam_break_lobovsky_2d" + suffix,
      {{"title",
        std::string("2-D dam break: the surge's arrival at the far wall against Lobovsky et al. (2014)") +
            variant},
       {"quantity", "T = t sqrt(g/H) when the front reaches the far wall, at l0 = H/30"},
       {"measured", fmt::format("T = {:.4f} (H/20: {:.4f})", fine.arrival, coarse.arrival)},
       {"reference",
        fmt::format(
            "Lobovsky et al. (2014), H = 300 mm, sensor 1 (3 mm above the floor on the far wall): its "
            "record rises between T = {:.3f} and {:.3f}; midpoint {:.4f}",
            rise[0], rise[1], expected)},
       {"error", fmt::format("{:+.1f} %", 100 * error)},
       {"tolerance", "5 %"},
       {"passed", std::abs(error) <= tol},
       {"notes",
        fmt::format(
            "examples/dam_break_lobovsky_2d.toml{}: column 2H x H (H = {} m), tank {} m long and {:g}H high "
            "(open top), default pressure settings, step at most 0.5 ms, run to T = {:.2f}. Front: as in "
            "dam_break_2d (right edge x + l0/2 of the furthest fluid particle within 2 l0 of the floor); "
            "arrival: the front's approach over the two spacings before the wall, extrapolated to the "
            "wall's face (within the last spacing the wall particles slow the leading particle before it "
            "touches; the table gives the front's own crossing of the face too). The experiment's "
            "arrival is the bracket of its digitised record around the rise (the last sample under 0.05 rho "
            "g "
            "H and the first above), +/- {:.3f} in T about the midpoint. Their tank was 150 mm wide (here: "
            "2-D) and their gate was lifted fast enough to count as an instantaneous release, so the surge "
            "here and there start alike. The same solver leads Martin & Moyce's front by far more "
            "(dam_break_2d): much of that lead belongs to how their column was released, which their paper "
            "does not describe well enough to model. How the arrival depends on l0, on the step and on the "
            "pressure settings: dam_break_lobovsky_2d_study below. From H/20 to H/30 the arrival moves by "
            "{:+.4f} ({} as l0 falls). Fluid particles lost: {} (H/20), {} (H/30). The series is in "
            "build/release/verification/dam_break_lobovsky_2d{}_front.csv.",
            overrides.empty() ? std::string() : fmt::format(" with {}", fmt::join(overrides, ", ")), fine.H,
            fine.tank_length, fine.tank_height / fine.H, fine.T.back(), half_width,
            fine.arrival - coarse.arrival, fine.arrival < coarse.arrival ? "earlier" : "later", coarse.lost,
            fine.lost, suffix)},
       {"table", table},
       {"columns",
        {"l0", "arrival T", "relative error", "against the sensor's bracket", "front at the face T"}},
       {"plot",
        {{"x_label", "T = t sqrt(g/H)"},
         {"y_label", "front x / H"},
         {"series",
          {{{"label", "MPS, l0 = H/20"}, {"style", "line"}, {"x", coarse.T}, {"y", coarse.front}},
           {{"label", "MPS, l0 = H/30"}, {"style", "line"}, {"x", fine.T}, {"y", fine.front}},
           {{"label", "Lobovsky et al. 2014: sensor 1's rise (bracket)"},
            {"style", "points"},
            {"x", {rise[0], rise[1]}},
            {"y", {wall, wall}}}}}}}});
  EXPECT_LE(std::abs(error), tol);
  EXPECT_EQ(fine.lost, 0u);
  EXPECT_EQ(coarse.lost, 0u);
}

}  // namespace

TEST(VerificationDamBreak, SurgeReachesTheFarWallWhenLobovskyMeasuredIt) { surge_arrival({}, "", ""); }

TEST(VerificationDamBreak, SurgeReachesTheFarWallWhenLobovskyMeasuredItConsistentScheme) {
  surge_arrival({"solver.scheme=consistent"}, "_consistent", ", consistent scheme");
}

namespace {

// Kinetic energy over the potential energy released at T = t sqrt(g/H) = 2,
// just before the surge meets the far wall, of the example at l0 = H/20
// with its step forced to `dt_max`; `overrides` go on top.
double energy_before_impact(const std::string& dt_max, const std::vector<std::string>& overrides) {
  std::vector<std::string> sets = {"simulation.particle_spacing=15mm", "time_step.dt_max=" + dt_max};
  sets.insert(sets.end(), overrides.begin(), overrides.end());
  Scenario sc = load_scenario_file(MPSOIL_SOURCE_DIR "/examples/dam_break_lobovsky_2d.toml", sets);
  const double H = sc.bodies.at(0).max[1];
  sc.end_time = 2.0 / std::sqrt(9.81 / H);
  Simulation sim(sc, {});
  const double l0 = sc.spacing;
  const double potential0 = mpsoil::testing::measure_fluid(sim.state().particles, 2, l0, 1.0).potential;
  while (sim.state().time < sc.end_time - 1e-12) sim.step();
  const auto m = mpsoil::testing::measure_fluid(sim.state().particles, 2, l0, 1.0);
  return m.kinetic / (potential0 - m.potential);
}

}  // namespace

// A step forced far below the Courant limit must not feed the flow energy.
// The classic density source (pressure.density_step_factor = 0) corrects
// the same share of the density error in every step, so the shorter the
// step the harder the same disorder kicks; run alongside as the control
// that shows this measure sees the gain.
TEST(VerificationDamBreak, ForcedShortStepsAddNoEnergyBeforeTheImpact) {
  const double at_example = energy_before_impact("0.5ms", {}), forced = energy_before_impact("0.125ms", {}),
               classic = energy_before_impact("0.125ms", {"pressure.density_step_factor=0"});
  const double tol = 0.05;
  const double error = std::max(forced, at_example) - 1.0;
  nlohmann::json table = nlohmann::json::array();
  for (const auto& [label, value] :
       std::vector<std::pair<std::string, double>>{{"0.5 ms (the example's), default", at_example},
                                                   {"0.125 ms, default", forced},
                                                   {"0.125 ms, density_step_factor = 0 (classic)", classic}})
    table.push_back({{"dt_max", label}, {"E_k / released at T = 2", value}});
  mpsoil::testing::record_verification(
      "dam_break_lobovsky_2d_short_step_energy",
      {{"title", "2-D dam break: no energy gained when the step is forced far below the Courant limit"},
       {"quantity", "E_k over the potential energy released at T = t sqrt(g/H) = 2, l0 = H/20"},
       {"measured",
        fmt::format("{:.3f} at dt_max 0.125 ms, {:.3f} at 0.5 ms (classic source at 0.125 ms: {:.2f})",
                    forced, at_example, classic)},
       {"reference", "E_k = E_p(0) - E_p - D, D >= 0 the viscous dissipation: at most 1"},
       {"error", fmt::format("{:+.1f} % (the larger of the two)", 100 * error)},
       {"tolerance", "5 % above 1"},
       {"passed", error <= tol},
       {"notes",
        fmt::format(
            "examples/dam_break_lobovsky_2d.toml at l0 = H/20 = 15 mm, run to T = 2 (the front some 4.5 H "
            "out, "
            "before it meets the far wall) with dt_max 0.5 ms and 0.125 ms; the Courant limit (0.2 l0 / "
            "|u|max) lies near 0.3 to 0.5 ms during the collapse, so 0.125 ms forces the step a quarter of "
            "it and below. The density term of the pressure source takes its stiffness from the step the "
            "Courant and acceleration limits allow (pressure.density_step_factor, docs/scenario.md). The "
            "classic form, rho/dt^2 of the step itself, is run as the control: {:.2f} times the energy the "
            "fall released.",
            classic)},
       {"table", table},
       {"columns", {"dt_max", "E_k / released at T = 2"}}});
  EXPECT_LE(forced, 1.0 + tol);
  EXPECT_LE(at_example, 1.0 + tol);
  // Some energy goes to viscosity and to the particles' own disorder, but
  // not most of it.
  EXPECT_GE(forced, 0.85);
  // The control: the measure sees the gain where it exists.
  EXPECT_GT(classic, 1.5);
}
