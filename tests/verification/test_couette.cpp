// Couette start-up with a moving wall on the shipped examples/couette_2d.toml:
// layer L = 0.1 m periodic along x, plate y = 0 fixed, plate y = L moving at
// U = 10 mm/s from t = 0, nu = 0.01 m^2/s (time scale L^2/nu = 1 s). Plates
// at y = 0 and L, half a spacing outside the last fluid rows (see
// channel_flow.hpp). Then the same with two layers of different viscosity,
// whose steady profile is piecewise linear.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

#include "channel_flow.hpp"
#include "scenario/loader.hpp"
#include "simulation/simulation.hpp"
#include "verification_record.hpp"

using namespace mpsoil;
using namespace mpsoil::testing;

namespace {

constexpr double kL = 0.1, kU = 0.01, kNu = 0.01;
constexpr std::array<double, 3> kTimes = {0.05, 0.15, 0.6};
const char* kExample = MPSOIL_SOURCE_DIR "/examples/couette_2d.toml";

// Period of 8 l0 along x (the least the Laplacian radius allows) and the
// step as a multiple of the explicit limit of the stiffest fluid (eta 10 Pa*s).
std::vector<std::string> channel_overrides(double l0, double dt_over_limit, double end_time) {
  const double dt = dt_over_limit * l0 * l0 / (2.0 * 2.0 * kNu);
  const double period = 8 * l0;
  return {fmt::format("simulation.particle_spacing={}", l0),
          fmt::format("simulation.end_time={}", end_time),
          fmt::format("time_step.dt_max={}", dt),
          fmt::format("time_step.dt_initial={}", dt),
          fmt::format("domain.max=[{}, 0.15]", period),
          fmt::format("bodies.layer.max=[{}, 0.1]", period),
          fmt::format("bodies.bottom.max=[{}, 0.0]", period),
          fmt::format("bodies.lid.max=[{}, 0.13]", period)};
}

struct CouetteRun {
  double l0 = 0.0, dt = 0.0, max_cross = 0.0;
  std::vector<double> times, errors;
  std::vector<nlohmann::json> profiles;
};

CouetteRun run_couette(double l0, double dt_over_limit) {
  const Scenario sc = load_scenario_file(kExample, channel_overrides(l0, dt_over_limit, kTimes.back()));
  Simulation sim(sc, {});
  CouetteRun run{.l0 = l0, .dt = sc.time_step.dt_max};
  for (double t : kTimes) {
    while (sim.state().time < t - 1e-9) {
      sim.step();
      run.max_cross = std::max(run.max_cross, max_cross_velocity(sim.state().particles));
    }
    const double now = sim.state().time;
    auto exact = [now](double y) { return couette_exact(y, now, kU, kNu, kL); };
    run.times.push_back(now);
    run.errors.push_back(relative_l2_error(sim.state().particles, exact));
    run.profiles.push_back(binned_profile(sim.state().particles, l0, kL, exact));
  }
  // The lid moved as prescribed (periodic: its particles wrapped, the
  // displacement did not).
  EXPECT_NEAR(sim.state().body_displacement[2][0], kU * sim.state().time, 1e-12);
  return run;
}

double worst(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

nlohmann::json plot_of(const std::string& file, const std::string& title,
                       const std::vector<nlohmann::json>& exact, const std::vector<std::string>& exact_labels,
                       const std::vector<nlohmann::json>& measured,
                       const std::vector<std::string>& measured_labels) {
  nlohmann::json series = nlohmann::json::array();
  for (std::size_t k = 0; k < exact.size(); ++k)
    series.push_back({{"label", exact_labels[k]}, {"style", "line"}, {"points", exact[k]}});
  for (std::size_t k = 0; k < measured.size(); ++k) {
    nlohmann::json pts = nlohmann::json::array();
    for (const auto& row : measured[k]) pts.push_back({row[1], row[0]});
    series.push_back({{"label", measured_labels[k]}, {"style", "markers"}, {"points", pts}});
  }
  return {
      {"file", file}, {"title", title}, {"x_label", "u_x [m/s]"}, {"y_label", "y [m]"}, {"series", series}};
}

// Two layers: eta_1 = 10 Pa*s below y = h, eta_2 = 2.5 Pa*s above, same
// density. The shear stress is uniform at steady state:
// tau = U / (h/eta_1 + (L - h)/eta_2), u = tau y/eta_1 below h and
// tau h/eta_1 + tau (y - h)/eta_2 above.
constexpr double kEta1 = 10.0, kEta2 = 2.5, kH = 0.05;
double two_layer_exact(double y) {
  const double tau = kU / (kH / kEta1 + (kL - kH) / kEta2);
  return y < kH ? tau * y / kEta1 : tau * kH / kEta1 + tau * (y - kH) / kEta2;
}

std::string two_layer_text() {
  std::ifstream in(kExample);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str() + R"(
[materials.thin]
model = "newtonian"
density = 1000.0
viscosity = "2.5 Pa*s"

[[bodies]]
name = "upper"
role = "fluid"
material = "thin"
shape = "box"
min = [0.0, 0.05]
max = [0.05, 0.1]
)";
}

struct TwoLayerRun {
  double l0 = 0.0, error = 0.0, max_abs = 0.0, max_cross = 0.0;
  nlohmann::json profile;
};

TwoLayerRun run_two_layer(double l0) {
  // Steady state: the slowest mode of the start-up decays within ~0.5 s
  // here and 3 s leave nothing of it. Backward Euler's steady state does not
  // depend on dt, so the step is large (80x the explicit limit).
  std::vector<std::string> ov = channel_overrides(l0, 80.0, 3.0);
  const double period = 8 * l0;
  ov.push_back(fmt::format("bodies.layer.max=[{}, {}]", period, kH));
  ov.push_back(fmt::format("bodies.upper.max=[{}, 0.1]", period));
  const Scenario sc = load_scenario_text(two_layer_text(), "couette_two_layers.toml", ov);
  Simulation sim(sc, {});
  TwoLayerRun run{.l0 = l0};
  while (sim.state().time < sc.end_time - 1e-9) {
    sim.step();
    run.max_cross = std::max(run.max_cross, max_cross_velocity(sim.state().particles));
  }
  const ParticleSet& ps = sim.state().particles;
  run.error = relative_l2_error(ps, two_layer_exact);
  run.profile = binned_profile(ps, l0, kL, two_layer_exact);
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.role[i] == ParticleRole::Fluid)
      run.max_abs = std::max(run.max_abs, std::abs(ps.vx[i] - two_layer_exact(ps.y[i])));
  return run;
}

}  // namespace

// Tolerances. Steady state (0.6 s): the mirror wall extends a linear
// profile exactly and the Laplacian of a linear function vanishes on the
// lattice however its rows have slid, so what is left is the start-up not
// yet decayed (0.3 % of the lid speed at 0.6 s) as backward Euler damps
// it: 0.5 %. Transient: the backward-Euler error, first order in dt (and dt
// falls as l0^2 at a fixed multiple of the explicit limit): 3 %, held from
// l0 = 2.5 mm on; at 5 mm the first time is only 4 steps after the
// impulsive start (5.3 %, measured) and is recorded, not held. At every time
// the error must fall with l0.
TEST(Couette, StartUpWithAMovingWall) {
  const std::vector<CouetteRun> runs = {run_couette(0.005, 20.0), run_couette(0.0025, 20.0),
                                        run_couette(0.00125, 20.0)};
  for (std::size_t r = 0; r < runs.size(); ++r) {
    EXPECT_LE(runs[r].errors.back(), 0.005) << "steady state, l0 " << runs[r].l0;
    for (std::size_t k = 0; r > 0 && k < kTimes.size(); ++k) {
      EXPECT_LE(runs[r].errors[k], 0.03) << "l0 " << runs[r].l0 << ", t " << kTimes[k];
      EXPECT_LT(runs[r].errors[k], runs[r - 1].errors[k]) << "l0 " << runs[r].l0 << ", t " << kTimes[k];
    }
    EXPECT_LT(runs[r].max_cross, 1e-9);
  }
  const bool passed = !::testing::Test::HasFailure();
  nlohmann::json table = nlohmann::json::array();
  for (const auto& r : runs) {
    nlohmann::json row = {{"l0 [mm]", r.l0 * 1e3}, {"dt [s]", r.dt}, {"dt / explicit limit", 20}};
    for (std::size_t k = 0; k < kTimes.size(); ++k)
      row[fmt::format("L2 error at t = {:g} s [%]", kTimes[k])] = 100 * r.errors[k];
    row["max |u_y| [m/s]"] = r.max_cross;
    table.push_back(row);
  }
  std::vector<nlohmann::json> exact, measured;
  std::vector<std::string> exact_labels, measured_labels;
  for (std::size_t k = 0; k < kTimes.size(); ++k) {
    nlohmann::json curve = nlohmann::json::array();
    for (int s = 0; s <= 100; ++s)
      curve.push_back({couette_exact(kL * s / 100.0, runs[1].times[k], kU, kNu, kL), kL * s / 100.0});
    exact.push_back(curve);
    exact_labels.push_back(fmt::format("exact, t = {:g} s", kTimes[k]));
    for (std::size_t r = 1; r < runs.size(); ++r) {
      measured.push_back(runs[r].profiles[k]);
      measured_labels.push_back(fmt::format("l0 = {:g} mm, t = {:g} s", runs[r].l0 * 1e3, kTimes[k]));
    }
  }
  record_verification(
      "couette_moving_wall",
      {{"title", "Couette start-up with a moving wall, implicit viscosity at 20x the explicit limit"},
       {"quantity", "relative L2 error of u_x at t = 0.05, 0.15, 0.6 s (l0 = 5, 2.5, 1.25 mm)"},
       {"measured",
        fmt::format("steady {:.3f} / {:.3f} / {:.3f} %; worst {:.2f} / {:.2f} / {:.2f} %",
                    100 * runs[0].errors.back(), 100 * runs[1].errors.back(), 100 * runs[2].errors.back(),
                    100 * worst(runs[0].errors), 100 * worst(runs[1].errors), 100 * worst(runs[2].errors))},
       {"exact", "u = U y/L - sum 2U(-1)^(n+1)/(n pi) sin(n pi y/L) exp(-n^2 pi^2 nu t/L^2)"},
       {"error", 100 * worst(runs[1].errors)},
       {"tolerance",
        "steady (0.6 s) 0.5 % at every l0; 3 % at every time from l0 = 2.5 mm; falling with l0 at every "
        "time"},
       {"passed", passed},
       {"notes",
        "examples/couette_2d.toml (L = 0.1 m, lid speed U = 10 mm/s from t = 0, nu = 0.01 m^2/s) with a "
        "period of 8 l0, "
        "backward-Euler viscosity at dt = 20 rho l0^2/(2 d eta). Plates at y = 0 and y = L, half a spacing "
        "outside "
        "the first and last fluid rows; the mirrored no-slip wall carries the lid's velocity. The transient "
        "error is "
        "the backward-Euler error of the impulsive start (at 5 mm the first time is 4 steps in: recorded, "
        "not held "
        "to 3 %)."},
       {"table", table},
       {"plots",
        {plot_of("couette_moving_wall.svg", "Couette start-up (lid at y = L moving at U)", exact,
                 exact_labels, measured, measured_labels)}}});
}

// Tolerances. Inside each layer the steady profile is linear, which the
// interior Laplacian and the mirror wall reproduce exactly; the error sits
// at the interface, where the harmonic pair viscosity 2 eta_i eta_j/(eta_i +
// eta_j) is the exact flux coefficient only for pairs placed symmetrically
// about it (a pair a below and b above would need (a + b)/(a/eta_1 + b/eta_2)).
// With a viscosity ratio of 4 that leaves ~1 % of the lid speed at the
// interface rows at l0 = 5 mm (measured 0.9 %): held to 2 % of U
// pointwise and 1 % in L2, and falling with l0.
TEST(Couette, TwoLayersOfDifferentViscosity) {
  const std::vector<TwoLayerRun> runs = {run_two_layer(0.005), run_two_layer(0.0025)};
  for (const auto& r : runs) {
    EXPECT_LE(r.error, 0.01) << "l0 " << r.l0;
    EXPECT_LE(r.max_abs, 0.02 * kU) << "l0 " << r.l0;
  }
  EXPECT_LT(runs[1].error, runs[0].error);
  EXPECT_LT(runs[1].max_abs, runs[0].max_abs);
  const bool passed = !::testing::Test::HasFailure();
  nlohmann::json table = nlohmann::json::array();
  for (const auto& r : runs)
    table.push_back({{"l0 [mm]", r.l0 * 1e3},
                     {"L2 error [%]", 100 * r.error},
                     {"max |u - u_exact| / U [%]", 100 * r.max_abs / kU},
                     {"max |u_y| [m/s]", r.max_cross}});
  nlohmann::json curve = nlohmann::json::array();
  for (int s = 0; s <= 200; ++s) curve.push_back({two_layer_exact(kL * s / 200.0), kL * s / 200.0});
  record_verification(
      "couette_two_layers",
      {{"title", "Steady Couette flow of two layers of different viscosity (harmonic pair viscosity)"},
       {"quantity",
        "relative L2 and max error of u_x at steady state (3 s), eta_1 = 10 Pa*s below y = 0.05 m, eta_2 = "
        "2.5 Pa*s above"},
       {"measured", fmt::format("L2 {:.2f} % / {:.2f} %, max {:.2f} % / {:.2f} % of U (l0 = 5 / 2.5 mm)",
                                100 * runs[0].error, 100 * runs[1].error, 100 * runs[0].max_abs / kU,
                                100 * runs[1].max_abs / kU)},
       {"exact", "piecewise linear, uniform shear stress tau = U/(h/eta_1 + (L - h)/eta_2)"},
       {"error", 100 * runs[1].error},
       {"tolerance", "L2 1 %, max 2 % of U, both falling with l0"},
       {"passed", passed},
       {"notes",
        "examples/couette_2d.toml with its fluid split at y = h = 0.05 m (the interface lies between two "
        "lattice rows) "
        "and the upper half given eta = 2.5 Pa*s, same density; backward Euler at 80x the explicit limit of "
        "the "
        "stiffer fluid, run to 3 s. The interface error comes from the plain harmonic mean, exact only for "
        "pairs symmetric about the interface. The rows drift slightly in y over the run (pressure response "
        "to the "
        "number density of the sheared lattice, max |u_y| in the table); the error is taken at each "
        "particle's own y."},
       {"table", table},
       {"plots",
        {plot_of("couette_two_layers.svg", "Two-layer Couette flow at steady state", {curve},
                 {"exact (piecewise linear)"}, {runs[0].profile, runs[1].profile},
                 {"l0 = 5 mm", "l0 = 2.5 mm"})}}});
}
