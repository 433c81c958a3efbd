// Verification of the elastic part of the elasto-viscoplastic soil in a
// dynamic problem (issue 36 item 3): the first bending mode of a cantilever
// plate, after the oscillating plate of Gray, Monaghan & Swift (2001). A
// plane-strain plate L = 0.2 m long and H = 0.02 m thick, clamped at x = 0
// by a fixed wall, no gravity, starts with the velocity of its first mode,
// v_y = V0 phi(x) / phi(L), and swings freely. Euler-Bernoulli:
//   omega = (k L)^2 / L^2 sqrt(E' H^2 / (12 rho)),  k L = 1.87510,
// with the plane-strain modulus E' = E / (1 - nu^2) = 4 G (incompressible).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "scenario/loader.hpp"
#include "simulation/simulation.hpp"
#include "verification_record.hpp"

namespace mpsoil {
namespace {

constexpr double kL = 0.2, kH = 0.02, kG = 1e6, kRho = 1000.0, kV0 = 0.01;
constexpr double kKL = 1.8751040687;

double mode_shape(double x) {
  const double k = kKL / kL;
  const double s = (std::cosh(kKL) + std::cos(kKL)) / (std::sinh(kKL) + std::sin(kKL));
  return std::cosh(k * x) - std::cos(k * x) - s * (std::sinh(k * x) - std::sin(k * x));
}

double exact_period() {
  const double omega = kKL * kKL / (kL * kL) * std::sqrt(4.0 * kG * kH * kH / (12.0 * kRho));
  return 2.0 * std::numbers::pi / omega;
}

struct Swing {
  double period = 0.0;
  int half_periods = 0;
  double amplitude_ratio = 0.0;  // the second half swing's amplitude over the first's
};

Swing swing(double l0, int steps_per_period) {
  const double period = exact_period();
  const std::string text = fmt::format(
      R"(
[simulation]
dimension = 2
particle_spacing = {l0}
end_time = {end}
gravity = [0, 0]
[solver]
scheme = "consistent"
[time_step]
dt_max = {dt}
[consistent]
# A thin plate: the pressure iteration's rate falls with the plate's
# thickness over its length, and a stiffer penalty restores it (at 10 the
# first step stalls at 2e-3 of the divergence tolerance's scale). The
# hourglass term is viscous (c_s G dt): in a solid it damps the bending,
# whose velocity is not linear, so it is kept small here.
penalty = 1000
stabilization = 0.1
[output]
frame_interval = 10
[materials.plate]
model = "elasto_viscoplastic"
density = {rho}
shear_modulus = {g}
yield_stress = 1e9
plastic_viscosity = 1
[[bodies]]
name = "plate"
role = "fluid"
material = "plate"
shape = "box"
min = [0, 0]
max = [{len}, {h}]
[[bodies]]
name = "clamp"
role = "fixed_wall"
material = "plate"
shape = "box"
wall = "solid"
min = [{wx}, {wy0}]
max = [0, {wy1}]
)",
      fmt::arg("l0", l0), fmt::arg("end", 1.25 * period), fmt::arg("dt", period / steps_per_period),
      fmt::arg("rho", kRho), fmt::arg("g", kG), fmt::arg("len", kL), fmt::arg("h", kH),
      fmt::arg("wx", -4 * l0), fmt::arg("wy0", -4 * l0), fmt::arg("wy1", kH + 4 * l0));
  const Scenario sc = load_scenario_text(text, "cantilever.toml", {});
  Simulation sim(sc, SimulationOptions{});
  ParticleSet& ps = sim.state().particles;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.role[i] != ParticleRole::Fluid) continue;
    ps.vy[i] = kV0 * mode_shape(ps.x[i]) / mode_shape(kL);
  }
  // The tip deflection by time: the mean y of the last column's particles,
  // chosen by id at the start (the neighbour search reorders particles).
  std::vector<char> is_tip;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.id[i] >= is_tip.size()) is_tip.resize(ps.id[i] + 1, 0);
    is_tip[ps.id[i]] = ps.role[i] == ParticleRole::Fluid && ps.x[i] > kL - l0;
  }
  std::vector<double> times, deflection;
  auto tip_y = [&] {
    const ParticleSet& p = sim.state().particles;
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (is_tip[p.id[i]]) {
        sum += p.y[i];
        ++count;
      }
    return count ? sum / double(count) : 0.0;
  };
  const double y0 = tip_y();
  while (sim.state().time < 1.25 * period) {
    sim.step();
    times.push_back(sim.state().time);
    deflection.push_back(tip_y() - y0);
  }
  // Zero crossings (linear between steps): at T/2, T, 3T/2, ... from a start at
  // zero deflection and the largest speed.
  std::vector<double> crossings;
  for (std::size_t k = 1; k < deflection.size(); ++k)
    if ((deflection[k - 1] > 0) != (deflection[k] > 0)) {
      const double f = deflection[k - 1] / (deflection[k - 1] - deflection[k]);
      crossings.push_back(times[k - 1] + f * (times[k] - times[k - 1]));
    }
  Swing s;
  if (crossings.size() < 2) return s;
  s.half_periods = int(crossings.size()) - 1;
  s.period = 2.0 * (crossings.back() - crossings.front()) / double(s.half_periods);
  // The swing's amplitude: the second half swing's largest deflection over
  // the first's (1 for an undamped swing).
  double first = 0.0, second = 0.0;
  for (std::size_t k = 0; k < deflection.size(); ++k) {
    if (times[k] < crossings[0]) first = std::max(first, deflection[k]);
    if (times[k] > crossings[0] && times[k] < crossings[1]) second = std::max(second, -deflection[k]);
  }
  s.amplitude_ratio = first > 0 ? second / first : 0.0;
  return s;
}

TEST(ElasticVibration, CantileverFirstModePeriod) {
  const double exact = exact_period();
  nlohmann::json rows = nlohmann::json::array();
  double worst = 0.0;
  for (const double l0 : {0.0025}) {
    const Swing s = swing(l0, 100);
    ASSERT_GE(s.half_periods, 1) << "l0 = " << l0;
    const double err = std::abs(s.period - exact) / exact;
    EXPECT_LT(err, 0.05) << "l0 = " << l0 << ": period " << s.period << " s vs " << exact << " s";
    worst = std::max(worst, err);
    rows.push_back({{"l0 [mm]", l0 * 1e3},
                    {"layers", int(std::lround(kH / l0))},
                    {"period [s]", s.period},
                    {"exact [s]", exact},
                    {"error", err},
                    {"amplitude after half a period", s.amplitude_ratio}});
  }
  testing::record_verification(
      "elastic_cantilever_vibration",
      {{"title",
        "Elasto-viscoplastic soil, elastic: first bending mode of a cantilever plate (consistent scheme)"},
       {"quantity", "period of the tip deflection, plate L 0.2 m x H 0.02 m, plane strain, no gravity"},
       {"measured", fmt::format("worst relative error {:.3g}", worst)},
       {"exact", fmt::format("Euler-Bernoulli, E' = 4 G: T = {:.5g} s", exact)},
       {"error", worst},
       {"tolerance", 0.05},
       {"passed", worst < 0.05},
       {"notes",
        "After Gray, Monaghan & Swift (2001). G = 1 MPa, rho = 1000 kg/m^3, started in the first mode at "
        "V0 = 0.01 m/s at the tip, clamped by a no-slip solid wall at x = 0; l0 = 2.5 mm (8 particles "
        "through the thickness), 100 steps a period, 1.25 periods; [consistent] penalty = 1000, "
        "stabilization = 0.1 (see the test). Timoshenko's shear and rotary inertia lower the exact "
        "frequency by about 0.7 % at L/H = 10. The implicit step damps the swing (the amplitude after half a "
        "period is listed): the coupled solve is backward Euler in velocity and stress, which loses about "
        "(omega dt)^2 of the energy a step, and the hourglass term adds a viscous loss."},
       {"columns",
        {"l0 [mm]", "layers", "period [s]", "exact [s]", "error", "amplitude after half a period"}},
       {"table", rows}});
}

}  // namespace
}  // namespace mpsoil
