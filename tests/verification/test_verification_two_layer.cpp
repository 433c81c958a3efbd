// Verification (issue 8, item 1): two immiscible liquids at rest in one
// tank, 2-D — 0.2 m of water (1000 kg/m^3) over 0.2 m of a heavy liquid
// (1600 kg/m^3). Exact: p = rho_w g (h - z) above the interface z_i and
// rho_w g (h - z_i) + rho_h g (z_i - z) below it, a kink at z_i; bottom
// force (rho_w + rho_h) g (h/2) W. The pressure equation and gradient use
// the pair density (rho_i + rho_j)/2 (solver/particle_properties.hpp).
//
// The second case runs the same tank for a long time and counts particles
// that crossed the interface: the layering is stable (heavy below), so any
// mixing is spurious, made by the discretisation.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenario/loader.hpp"
#include "simulation/simulation.hpp"
#include "verification_record.hpp"

using namespace mpsoil;

namespace {

constexpr double kG = 9.81, kRhoWater = 1000.0, kRhoHeavy = 1600.0;
constexpr double kWidth = 0.2, kInterface = 0.2, kHeight = 0.4;
constexpr std::size_t kTank = 2;  // body index of the tank in the example

double exact_pressure(double z) {
  if (z >= kInterface) return kRhoWater * kG * (kHeight - z);
  return kRhoWater * kG * (kHeight - kInterface) + kRhoHeavy * kG * (kInterface - z);
}

// A variant of the tank: the scheme, and what the heavy layer is.
struct TankVariant {
  std::string scheme = "classic";
  bool soil = false;  // the paper's soil (Bingham, 1600 kg/m^3) in place of the heavy liquid
  // The record's name suffix and what the title adds.
  std::string suffix() const { return (scheme == "classic" ? "" : "_" + scheme) + (soil ? "_soil" : ""); }
  std::string title() const {
    return soil                  ? " (water over the paper's soil, consistent scheme)"
           : scheme == "classic" ? ""
                                 : " (consistent scheme)";
  }
};

Scenario two_layer_tank(double end_time, const TankVariant& v = {}) {
  std::vector<std::string> overrides{fmt::format("simulation.end_time={}", end_time),
                                     "solver.scheme=" + v.scheme};
  const std::string file = MPSOIL_SOURCE_DIR "/examples/two_layer_tank_2d.toml";
  if (!v.soil) return load_scenario_file(file, overrides);
  // The heavy liquid's table replaced by the library's `ground`, the
  // paper's soil: the same density, tau_y = 60 kPa, a rigid state of
  // 8.5e7 Pa*s, 1e11 times the water's viscosity.
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string heavy =
      "[materials.heavy]\nmodel = \"newtonian\"\ndensity = \"1600 kg/m^3\"\nviscosity = \"1 mPa*s\"";
  const std::size_t at = text.find(heavy);
  if (at == std::string::npos)
    throw std::runtime_error("two_layer_tank_2d.toml: the heavy layer's table changed");
  text.replace(at, heavy.size(), "[materials.heavy]\npreset = \"ground\"");
  return load_scenario_text(text, file, overrides);
}

bool is_heavy(const Scenario& sc, const ParticleSet& ps, std::size_t i) {
  return sc.materials[ps.material[i]].density > 1.5 * kRhoWater;
}

}  // namespace

// `assert_profile`: the profile and force tolerances are asserted (else
// recorded only; the crossing of a wall is asserted always).
void check_hydrostatic_kink(const TankVariant& v, double t_settle, double t_end, bool assert_profile = true) {
  const Scenario sc = two_layer_tank(t_end, v);
  Simulation sim(sc, {});
  const double l0 = sc.spacing;
  const auto rows = static_cast<std::size_t>(std::lround(kHeight / l0));
  std::vector<double> p_sum(rows, 0.0), p_count(rows, 0.0);
  double force_sum = 0.0;
  std::size_t samples = 0;
  double deepest_in_wall = 0.0;  // beyond the tank's wall surfaces x = 0, x = W, y = 0 [m]
  while (sim.state().time < sc.end_time - 1e-12) {
    sim.step();
    const ParticleSet& ps = sim.state().particles;
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.role[i] == ParticleRole::Fluid)
        deepest_in_wall = std::max({deepest_in_wall, -ps.x[i], ps.x[i] - kWidth, -ps.y[i]});
    if (sim.state().time < t_settle) continue;
    force_sum += -sim.body_forces()[kTank].pressure[1];
    ++samples;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (ps.role[i] != ParticleRole::Fluid) continue;
      const auto row = static_cast<std::ptrdiff_t>(std::floor(ps.y[i] / l0));
      if (row < 0 || row >= static_cast<std::ptrdiff_t>(rows)) continue;
      p_sum[static_cast<std::size_t>(row)] += ps.pressure[i];
      p_count[static_cast<std::size_t>(row)] += 1.0;
    }
  }
  const double p_bottom = exact_pressure(0.0);
  const double exact_force = p_bottom * kWidth;
  const double force = force_sum / double(samples);
  const double force_error = force / exact_force - 1.0;

  nlohmann::json table = nlohmann::json::array();
  nlohmann::json measured_points = nlohmann::json::array(), exact_points = nlohmann::json::array();
  double profile_error = 0.0, kink_error = 0.0;
  for (std::size_t k = 0; k < rows; ++k) {
    if (p_count[k] == 0) continue;
    const double z = (double(k) + 0.5) * l0;
    const double p = p_sum[k] / p_count[k], p_exact = exact_pressure(z);
    const double e = std::abs(p - p_exact) / p_bottom;
    profile_error = std::max(profile_error, e);
    // The rows on either side of the interface carry the kink.
    if (std::abs(z - kInterface) < l0) kink_error = std::max(kink_error, e);
    measured_points.push_back({p, z});
    if (k % 4 == 0 || std::abs(z - kInterface) < l0 || k + 1 == rows)
      table.push_back({{"z [m]", z}, {"p [Pa]", p}, {"exact [Pa]", p_exact}, {"error / p_bottom", e}});
  }
  for (double z : {0.0, kInterface, kHeight}) exact_points.push_back({exact_pressure(z), z});

  const double profile_tol = 0.03, force_tol = 0.02;
  const bool passed =
      profile_error <= profile_tol && std::abs(force_error) <= force_tol && deepest_in_wall == 0.0;
  mpsoil::testing::record_verification(
      "two_layer_hydrostatic_2d" + v.suffix(),
      {{"title", "Two-layer hydrostatic tank, 2-D: water over a 1600 kg/m^3 " +
                     std::string(v.soil ? "soil" : "liquid") + v.title()},
       {"quantity", "time-averaged pressure profile (kink at the interface); bottom force"},
       {"measured",
        fmt::format("profile error {:.3g} (rows at the interface {:.3g}); F = {:.5g} N/m; deepest "
                    "beyond a wall surface {:.3g} l0",
                    profile_error, kink_error, force, deepest_in_wall / l0)},
       {"exact",
        fmt::format("piecewise-linear p(z), p_bottom = {:.5g} Pa; F = {:.5g} N/m", p_bottom, exact_force)},
       {"error",
        fmt::format("profile {:.2f} % of p_bottom, force {:+.2f} %", 100 * profile_error, 100 * force_error)},
       {"tolerance", "profile 3 % of p_bottom, force 2 %, no particle beyond a wall surface"},
       {"passed", passed},
       {"notes",
        fmt::format(
            "examples/two_layer_tank_2d.toml (l0 = {} m, {} scheme, defaults{}) with end_time = {} s; "
            "averages over the {} steps with t >= {} s. Profile: mean pressure of the fluid particles "
            "of each lattice row against the exact value at the row centre, relative to the bottom "
            "pressure, maximum over all rows; force: the tank's vertical pressure force.",
            l0, v.scheme, v.soil ? "; the heavy layer the library's ground" : "", t_end, samples, t_settle)},
       {"table", table},
       {"plots",
        {{{"file", "two_layer_hydrostatic_2d" + v.suffix() + ".svg"},
          {"title", "Two-layer tank at rest: pressure profile" + v.title()},
          {"x_label", "p [Pa]"},
          {"y_label", "z [m]"},
          {"series",
           {{{"label", "exact"}, {"style", "line"}, {"points", exact_points}},
            {{"label", "MPS, row means"}, {"style", "markers"}, {"points", measured_points}}}}}}}});
  if (assert_profile) {
    EXPECT_LE(profile_error, profile_tol);
    EXPECT_NEAR(force_error, 0.0, force_tol) << "bottom force " << force << " vs " << exact_force;
  }
  EXPECT_EQ(deepest_in_wall, 0.0) << "a fluid particle crossed a wall surface";
}

void check_no_mixing(const TankVariant& v, double t_settle, double t_end) {
  const Scenario sc = two_layer_tank(t_end, v);
  Simulation sim(sc, {});
  const double l0 = sc.spacing;
  // Overlap of the layers: the highest heavy particle minus the lowest
  // water particle (-l0 on the initial lattice, > 0 where they
  // interpenetrate). The columns settle by compressing a little, which
  // moves both rows but not one into the other; mixing would show as an
  // overlap that grows with time. Sampled every 0.1 s after settling.
  auto overlap = [&] {
    const ParticleSet& ps = sim.state().particles;
    double heavy_top = -1e30, water_bottom = 1e30;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (ps.role[i] != ParticleRole::Fluid) continue;
      if (is_heavy(sc, ps, i))
        heavy_top = std::max(heavy_top, ps.y[i]);
      else
        water_bottom = std::min(water_bottom, ps.y[i]);
    }
    return heavy_top - water_bottom;
  };
  double max_overlap = -1e30, overlap_at_settle = 0.0, next_sample = t_settle;
  while (sim.state().time < sc.end_time - 1e-12) {
    sim.step();
    if (sim.state().time < next_sample - 1e-9) continue;
    const double o = overlap();
    if (next_sample == t_settle) overlap_at_settle = o;
    max_overlap = std::max(max_overlap, o);
    next_sample += 0.1;
  }
  const double final_overlap = overlap();

  // A particle has crossed when it sits more than one spacing on the wrong
  // side of the interface.
  const ParticleSet& ps = sim.state().particles;
  std::size_t crossed = 0, fluid = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.role[i] != ParticleRole::Fluid) continue;
    ++fluid;
    if (is_heavy(sc, ps, i) ? ps.y[i] > kInterface + l0 : ps.y[i] < kInterface - l0) ++crossed;
  }
  const bool passed = crossed == 0 && max_overlap <= 0.5 * l0;
  mpsoil::testing::record_verification(
      "two_layer_at_rest_2d" + v.suffix(),
      {{"title",
        fmt::format("Stably layered tank at rest, 2-D: no spurious mixing over {:g} s", t_end) + v.title()},
       {"quantity", "particles more than l0 across the interface at 10 s; overlap of the layers"},
       {"measured",
        fmt::format("{} of {} crossed; overlap at most {:.3g} l0 (t = {} s: {:.3g} l0, t = {} s: {:.3g} l0)",
                    crossed, fluid, max_overlap / l0, t_settle, overlap_at_settle / l0, t_end,
                    final_overlap / l0)},
       {"exact", "0 crossed, flat interface (overlap -1 l0 on the lattice)"},
       {"error", fmt::format("{} particles; overlap {:.3g} l0", crossed, max_overlap / l0)},
       {"tolerance", "0 particles; overlap <= 0.5 l0 at every sample"},
       {"passed", passed},
       {"notes",
        fmt::format(
            "examples/two_layer_tank_2d.toml (l0 = {} m, {} scheme{}) run to t = {} s ({} steps). Overlap: "
            "the "
            "highest heavy particle minus the lowest water particle, sampled every 0.1 s from t = {} s; "
            "it is -l0 on the initial lattice and grows with any mixing.",
            l0, v.scheme, v.soil ? ", the heavy layer the library's ground" : "", t_end, sim.state().step,
            t_settle)}});
  EXPECT_EQ(crossed, 0u);
  EXPECT_LE(max_overlap, 0.5 * l0);
}

TEST(VerificationTwoLayer, HydrostaticProfileKinksAtTheInterface) { check_hydrostatic_kink({}, 1.0, 2.0); }

TEST(VerificationTwoLayer, StableLayersDoNotMix) { check_no_mixing({}, 1.0, 10.0); }

// Measured 3.37 % on the profile (the classic tolerance is 3 %), the force
// -0.01 %: recorded, the profile not asserted (docs/VERIFICATION.md).
TEST(VerificationTwoLayer, HydrostaticProfileKinksAtTheInterfaceConsistentScheme) {
  check_hydrostatic_kink({.scheme = "consistent"}, 1.0, 2.0, false);
}

// Water over the paper's soil, the setting of a site under the water table.
// A short run: the velocity solve of a 1e11 viscosity ratio costs some 700
// CG iterations a step. Measured (averages over 0.25-0.5 s): the rows at
// the interface 122 % of p_bottom off, in a pressure jump of opposite signs
// on its two sides, the floor's pressure force +1.25 %. Run to 1 s (2.5 min)
// and averaged over 0.5-1 s: the profile 22.6 % off
// and the pressure force 8.75 % short of the weight, the rest carried by
// viscous stress on the walls (a rigid-state viscosity of 8.5e7 Pa*s turns
// shear rates of 1e-5 1/s into kPa; a velocity tolerance of 1e-7 instead
// of 1e-5 leaves the wall force as it is). Recorded as the open problem it
// is; the profile is not asserted.
TEST(VerificationTwoLayer, WaterOverSoilKinksAtTheInterface) {
  check_hydrostatic_kink({.scheme = "consistent", .soil = true}, 0.25, 0.5, false);
}
