// Verification (theory §6) of thin layers under the consistent scheme: the
// 2-D viscous gravity current against Huppert (1982), and the 2-D Bingham
// heap against the shallow yield-stress shape (examples/gravity_current_2d.toml,
// examples/bingham_heap_2d.toml). Both spread beside a free-slip symmetry
// wall on a no-slip floor.
//
// The reference of the current's front is twofold: Huppert's late-time
// similarity solution x_N = 1.411 (g A^3 t / (3 nu))^(1/5), and the 1-D
// lubrication equation h_t = g/(3 nu) (h^3 h_x)_x solved here from the same
// rectangle, which shows how close to the similarity solution the current
// is at the times compared (the exponent over [T/2, T] is 0.195 there, not
// yet 1/5).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "scenario/loader.hpp"
#include "simulation/simulation.hpp"
#include "temp_dir.hpp"
#include "verification_record.hpp"

using namespace mpsoil;

namespace {

constexpr double kGravity = 9.81;

// The rectangle of both examples: length, height [m].
constexpr double kLength = 0.1, kHeight = 0.05, kArea = kLength * kHeight;

struct FrontSample {
  double time, front;
};

// Runs a 2-D example and samples the front (the rightmost fluid particle's
// x + l0/2) and the centre height (the top of the fluid within 2 l0 of the
// symmetry wall, + l0/2) every `interval`.
struct SpreadRun {
  std::vector<FrontSample> front;
  double centre_height = 0.0;  // at the end
  double final_speed = 0.0;    // largest fluid speed at the end [m/s]
  double spacing = 0.0;
};

SpreadRun run_spread(const std::string& example, double spacing, double end_time, double interval) {
  const Scenario sc = load_scenario_file(
      std::string(MPSOIL_SOURCE_DIR "/examples/") + example,
      {fmt::format("simulation.particle_spacing={}", spacing),
       fmt::format("simulation.end_time={}", end_time), fmt::format("output.frame_interval={}", interval)});
  SpreadRun run;
  run.spacing = spacing;
  double next = interval;
  // With an output folder the run lands on the frame times (every
  // `interval`) as `mpsoil run` does, so its steps are the user's.
  const mpsoil::testing::TempDir out;
  SimulationOptions opt;
  opt.out_dir = out.path() / fmt::format("l0_{:g}", 1e4 * spacing);
  opt.observer = [&](const Simulation& sim) {
    const SimulationState& s = sim.state();
    if (s.time < next - 1e-9) return true;
    next += interval;
    const ParticleSet& ps = s.particles;
    double front = 0.0, top = 0.0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (ps.role[i] != ParticleRole::Fluid) continue;
      front = std::max(front, ps.x[i]);
      if (ps.x[i] < 2 * spacing) top = std::max(top, ps.y[i]);
    }
    run.front.push_back({s.time, front + 0.5 * spacing});
    run.centre_height = top + 0.5 * spacing;
    return true;
  };
  Simulation sim(sc, std::move(opt));
  sim.run();
  const ParticleSet& ps = sim.state().particles;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.role[i] == ParticleRole::Fluid) run.final_speed = std::max(run.final_speed, norm(ps.velocity(i)));
  return run;
}

double huppert_front(double t, double nu) {
  return 1.411 * std::pow(kGravity * std::pow(kArea, 3) * t / (3 * nu), 0.2);
}

// Front of the 1-D lubrication equation from the rectangle, at the times
// asked: explicit finite volumes (face h^3 the mean of its cells'), the
// front the end of the last cell holding more than 1 um. Cells of dx =
// 1 mm; 2 mm changes the front by under 1 %.
std::vector<double> lubrication_front(double nu, const std::vector<double>& times) {
  const double dx = 1e-3, domain = 0.6;
  const auto n = static_cast<std::size_t>(domain / dx);
  std::vector<double> h(n), flux(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) h[i] = (double(i) + 0.5) * dx < kLength ? kHeight : 0.0;
  const double k = kGravity / (3 * nu);
  std::vector<double> fronts;
  double t = 0.0;
  for (const double target : times) {
    while (t < target - 1e-12) {
      const double h_max = *std::max_element(h.begin(), h.end());
      const double dt = std::min(0.2 * dx * dx / (k * std::pow(h_max, 3)), target - t);
      for (std::size_t f = 1; f < n; ++f) {
        const double h3 = 0.5 * (std::pow(h[f], 3) + std::pow(h[f - 1], 3));
        flux[f] = -k * h3 * (h[f] - h[f - 1]) / dx;
      }
      for (std::size_t i = 0; i < n; ++i) h[i] = std::max(0.0, h[i] + dt * (flux[i] - flux[i + 1]) / dx);
      t += dt;
    }
    std::size_t last = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (h[i] > 1e-6) last = i;
    fronts.push_back(double(last + 1) * dx);
  }
  return fronts;
}

// Least-squares slope of log x against log t over the samples with t >= t0.
double late_exponent(const std::vector<double>& t, const std::vector<double>& x, double t0) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t0 - 1e-9) continue;
    const double a = std::log(t[i]), b = std::log(x[i]);
    sx += a, sy += b, sxx += a * a, sxy += a * b, ++n;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace

TEST(VerificationThinLayers, ViscousGravityCurrentAgainstHuppert) {
  constexpr double kNu = 0.1, kEnd = 100.0, kInterval = 5.0;
  const std::vector<double> spacings{0.005, 0.0025};
  std::vector<SpreadRun> runs;
  for (const double l0 : spacings) runs.push_back(run_spread("gravity_current_2d.toml", l0, kEnd, kInterval));

  std::vector<double> times;
  for (const FrontSample& s : runs.front().front) times.push_back(s.time);
  ASSERT_GE(times.size(), 10u);
  ASSERT_NEAR(times.back(), kEnd, 1e-6);
  const std::vector<double> lub = lubrication_front(kNu, times);
  const double lub_exponent = late_exponent(times, lub, kEnd / 2);

  nlohmann::json table = nlohmann::json::array();
  std::vector<double> prefactor_error, exponent, exponent_error;
  for (const SpreadRun& r : runs) {
    ASSERT_EQ(r.front.size(), times.size());
    std::vector<double> x;
    for (const FrontSample& s : r.front) x.push_back(s.front);
    prefactor_error.push_back(x.back() / huppert_front(kEnd, kNu) - 1.0);
    exponent.push_back(late_exponent(times, x, kEnd / 2));
    exponent_error.push_back(exponent.back() / lub_exponent - 1.0);
  }
  for (std::size_t k = 0; k < times.size(); k += 2) {
    nlohmann::json row{{"t [s]", times[k]},
                       {"Huppert x_N [m]", huppert_front(times[k], kNu)},
                       {"lubrication x_N [m]", lub[k]}};
    for (std::size_t s = 0; s < runs.size(); ++s)
      row[fmt::format("x_N, l0 = {:g} mm [m]", 1000 * spacings[s])] = runs[s].front[k].front;
    table.push_back(row);
  }
  const double fine = prefactor_error.back(), coarse = prefactor_error.front();
  constexpr double kTolerance = 0.05;
  const bool prefactor_ok = std::abs(fine) <= kTolerance && std::abs(fine) < std::abs(coarse);
  const bool exponent_ok = std::abs(exponent_error.back()) <= kTolerance;
  mpsoil::testing::record_verification(
      "gravity_current_2d",
      {{"title", "Viscous gravity current, 2-D, against Huppert (1982) (consistent scheme)"},
       {"quantity", fmt::format("front x_N at t = {:g} s; exponent of x_N ~ t^a fitted over [{:g}, {:g}] s",
                                kEnd, kEnd / 2, kEnd)},
       {"measured",
        fmt::format("x_N = {:.4f} m (l0 = 5 mm), {:.4f} m (2.5 mm); a = {:.3f}, {:.3f}",
                    runs[0].front.back().front, runs[1].front.back().front, exponent[0], exponent[1])},
       {"exact",
        fmt::format("Huppert x_N = 1.411 (g A^3 t/(3 nu))^(1/5) = {:.4f} m, a = 1/5; the 1-D lubrication "
                    "equation from the same rectangle: x_N = {:.4f} m, a = {:.3f} over the window",
                    huppert_front(kEnd, kNu), lub.back(), lub_exponent)},
       {"error", fmt::format("prefactor {:+.1f} % (5 mm), {:+.1f} % (2.5 mm) against Huppert; exponent "
                             "{:+.1f} %, {:+.1f} % against the lubrication solution's",
                             100 * coarse, 100 * fine, 100 * exponent_error[0], 100 * exponent_error[1])},
       {"tolerance",
        "prefactor 5 % at 2.5 mm and falling with l0 (asserted); exponent 5 % (not asserted, see "
        "the notes)"},
       {"passed", prefactor_ok && exponent_ok},
       {"notes",
        fmt::format(
            "tests/verification/test_thin_layers.cpp, examples/gravity_current_2d.toml: A = 0.1 m x 0.05 m "
            "beside a free-slip symmetry wall, no-slip floor, nu = {:g} m^2/s, dt_max 0.25 s. The front is "
            "the "
            "rightmost fluid particle's x + l0/2. The lubrication solution is within 1.3 % of Huppert's from "
            "t = 30 s on, so the similarity solution is the reference there. The current falls behind it as "
            "it "
            "thins ({:.0f} and {:.0f} particles across at the end), and the more the coarser: the exponent "
            "over the window is short of the lubrication solution's by the percentages above, which the "
            "refinement from 5 to 2.5 mm does not close. A steady film on an incline, 5 particles thick, "
            "carries its exact flux within +2.6 % (the flow inside a thin layer is right); the lag is at the "
            "front, where a no-slip contact line moves. The exponent is recorded, not asserted.",
            kNu, kArea / runs[0].front.back().front / spacings[0],
            kArea / runs[1].front.back().front / spacings[1])},
       {"columns", nlohmann::json::array({"t [s]", "Huppert x_N [m]", "lubrication x_N [m]",
                                          "x_N, l0 = 5 mm [m]", "x_N, l0 = 2.5 mm [m]"})},
       {"table", table}});
  EXPECT_LE(std::abs(fine), kTolerance) << "front at 2.5 mm against Huppert";
  EXPECT_LT(std::abs(fine), std::abs(coarse)) << "the front error must fall with l0";
}

TEST(VerificationThinLayers, BinghamHeapCentreHeight) {
  constexpr double kTauY = 10.0, kRho = 1000.0, kEnd = 4.0, kSpacing = 0.0025;
  const SpreadRun r = run_spread("bingham_heap_2d.toml", kSpacing, kEnd, 0.25);
  ASSERT_FALSE(r.front.empty());
  const double base = (3 * kArea / (2 * std::sqrt(2 * kTauY / (kRho * kGravity))));
  const double x_f = std::pow(base, 2.0 / 3.0);
  const double h0 = std::sqrt(2 * kTauY * x_f / (kRho * kGravity));
  const double error = r.centre_height / h0 - 1.0;
  const double front_error = r.front.back().front / x_f - 1.0;
  // The front a second before the end: the heap has stopped.
  const FrontSample& before = r.front[r.front.size() - 5];
  constexpr double kTolerance = 0.03;
  mpsoil::testing::record_verification(
      "bingham_heap_2d",
      {{"title", "Bingham heap, 2-D: centre height at rest (consistent scheme)"},
       {"quantity", fmt::format("height of the heap at the symmetry wall at t = {:g} s", kEnd)},
       {"measured",
        fmt::format("h(0) = {:.2f} mm; run-out x_f = {:.4f} m ({:.4f} m at t = {:g} s); largest "
                    "speed at the end {:.2g} m/s",
                    1000 * r.centre_height, r.front.back().front, before.front, before.time, r.final_speed)},
       {"exact",
        fmt::format("shallow yield-stress heap tau_y = rho g h |dh/dx|: h(0) = sqrt(2 tau_y x_f/(rho g)) "
                    "= {:.2f} mm, x_f = {:.4f} m",
                    1000 * h0, x_f)},
       {"error", fmt::format("centre height {:+.2f} %; run-out {:+.1f} % (not asserted)", 100 * error,
                             100 * front_error)},
       {"tolerance", "centre height 3 %"},
       {"passed", std::abs(error) <= kTolerance},
       {"notes",
        fmt::format(
            "tests/verification/test_thin_layers.cpp, examples/bingham_heap_2d.toml at l0 = {:g} mm: the "
            "rectangle of gravity_current_2d of a Bingham fluid, tau_y = {:g} Pa (tau' = tau_y/(rho g H) = "
            "0.02), eta_p = 1 Pa*s, C_y = 1e-5, dt_max 5 ms. The heap comes to rest within 3 s (its front "
            "then creeps at 0.04 mm/s). At l0 = 5 mm "
            "the centre height is +8.5 % and the run-out -14.7 % (measured once, "
            "`mpsoil run examples/bingham_heap_2d.toml`). The shallow theory's front has an infinite slope; "
            "the heap's nose, a few particles high, stops short of it (-12.8 % at 2.5 mm), and the mass it "
            "holds back makes no difference at the centre.",
            1000 * kSpacing, kTauY)}});
  EXPECT_LE(std::abs(error), kTolerance) << r.centre_height << " vs " << h0;
  EXPECT_LT(std::abs(r.front.back().front - before.front), 0.2 * kSpacing) << "the heap must have stopped";
}
