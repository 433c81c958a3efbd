// The elasto-viscoplastic law itself (models/elasto_viscoplastic), on
// homogeneous paths with closed forms: elastic below yield, the return to
// the von Mises surface of the rate-independent limit, the Bingham
// overstress of a steady flow, softening along its analytic path, the two
// strength conventions and the bulk modulus; and the bad input of the
// issue (each refused naming the key and the range) through the loader.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "models/elasto_viscoplastic.hpp"
#include "scenario/loader.hpp"

namespace mpsoil {
namespace {

using Params = ElastoViscoplasticModel::Parameters;

constexpr double kG = 2e6, kTau = 30e3;

TEST(ElastoViscoplastic, ElasticBelowYieldReturnsTheTrialUnchanged) {
  const ElastoViscoplasticModel m(
      Params{.shear_modulus = kG, .yield_stress = kTau, .plastic_viscosity = 100});
  const SymTensor trial{1e3, -4e3, 3e3, 2e3, -1e3, 5e2};
  ASSERT_LT(equivalent_shear(trial), kTau);
  const StressUpdate u = m.return_map(trial, 0.0, 0.1);
  EXPECT_EQ(u.stress, trial);
  EXPECT_EQ(u.plastic_strain, 0.0);
  EXPECT_EQ(u.elastic_ratio, 1.0);
}

TEST(ElastoViscoplastic, RateIndependentLimitReturnsRadiallyToTheYieldSurface) {
  // eta_p dt-small against G dt: the overstress eta_p gamma_p vanishes.
  const ElastoViscoplasticModel m(
      Params{.shear_modulus = kG, .yield_stress = kTau, .plastic_viscosity = 1e-6});
  const SymTensor trial{20e3, -50e3, 30e3, 25e3, -10e3, 5e3};
  const double tau_trial = equivalent_shear(trial);
  const StressUpdate u = m.return_map(trial, 0.0, 1.0);
  EXPECT_NEAR(equivalent_shear(u.stress), kTau, 1e-9 * kTau);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(u.stress[k], trial[k] * kTau / tau_trial, 1e-9 * kTau);
  EXPECT_NEAR(u.plastic_strain, (tau_trial - kTau) / kG, 1e-12);
  EXPECT_NEAR(u.elastic_ratio, kTau / tau_trial, 1e-12);
}

TEST(ElastoViscoplastic, SteadyFlowCarriesTheBinghamOverstress) {
  // A particle at yield sheared at gamma_dot for many steps: the stress
  // settles at tau_y + eta_p gamma_dot, the bingham model's flowing state.
  const double eta = 5e3, rate = 0.4, dt = 0.01;
  const ElastoViscoplasticModel m(
      Params{.shear_modulus = kG, .yield_stress = kTau, .plastic_viscosity = eta});
  SymTensor s{};
  double xi = 0.0;
  for (int step = 0; step < 4000; ++step) {
    SymTensor trial = s;
    trial[3] += kG * dt * rate;  // 2 G dt D_xy with D_xy = gamma_dot / 2
    const StressUpdate u = m.return_map(trial, xi, dt);
    s = u.stress;
    xi = u.plastic_strain;
  }
  EXPECT_NEAR(s[3], kTau + eta * rate, 1e-6 * kTau);
  // Everything beyond the elastic strain at yield is plastic.
  EXPECT_NEAR(xi, 4000 * dt * rate - s[3] / kG, 1e-9);
}

// The exact softening path of monotonic simple shear, rate independent:
// tau = k(xi) with xi = gamma - tau / G, solved by bisection on tau.
double exact_softening_stress(double gamma, double peak, double d_rem, double xi95) {
  if (gamma * kG <= peak) return kG * gamma;
  double lo = 0.0, hi = peak;
  for (int it = 0; it < 200; ++it) {
    const double tau = 0.5 * (lo + hi);
    const double xi = gamma - tau / kG;
    const double k = (d_rem + (1 - d_rem) * std::exp(-3 * xi / xi95)) * peak;
    (tau > k ? hi : lo) = tau;
  }
  return 0.5 * (lo + hi);
}

TEST(ElastoViscoplastic, SofteningFollowsItsAnalyticPathToTheRemouldedStrength) {
  const double d_rem = 0.3, xi95 = 0.05;
  const ElastoViscoplasticModel m(Params{.shear_modulus = kG,
                                         .yield_stress = kTau,
                                         .plastic_viscosity = 1e-6,
                                         .remoulded_ratio = d_rem,
                                         .softening_strain = xi95});
  SymTensor s{};
  double xi = 0.0, gamma = 0.0, worst = 0.0;
  const double dgamma = 2e-4;
  for (int step = 0; step < 1000; ++step) {
    gamma += dgamma;
    SymTensor trial = s;
    trial[3] += kG * dgamma;
    const StressUpdate u = m.return_map(trial, xi, 1.0);
    s = u.stress;
    xi = u.plastic_strain;
    const double exact = exact_softening_stress(gamma, kTau, d_rem, xi95);
    worst = std::max(worst, std::abs(s[3] - exact) / kTau);
  }
  // Backward Euler on the plastic strain, exact for the elastic part: the
  // path agrees to the step's first-order error, and ends remoulded.
  EXPECT_LT(worst, 2e-3);
  EXPECT_NEAR(s[3], d_rem * kTau, 0.01 * kTau);
}

TEST(ElastoViscoplastic, TheCompressionConventionMakesTauYTheUndrainedStrength) {
  const ElastoViscoplasticModel shear(
      Params{.shear_modulus = kG, .yield_stress = kTau, .plastic_viscosity = 1});
  const ElastoViscoplasticModel comp(Params{
      .shear_modulus = kG, .yield_stress = kTau, .plastic_viscosity = 1, .compression_convention = true});
  EXPECT_DOUBLE_EQ(shear.peak_shear_yield(), kTau);
  // Uniaxial: sigma_1 - sigma_3 = sqrt(3 J2); at yield it is 2 tau_y = 2 s_u.
  EXPECT_NEAR(std::sqrt(3.0) * comp.peak_shear_yield(), 2.0 * kTau, 1e-9 * kTau);
}

TEST(ElastoViscoplastic, BulkModulusFromPoissonsRatio) {
  const ElastoViscoplasticModel incompressible(
      Params{.shear_modulus = kG, .yield_stress = kTau, .plastic_viscosity = 1});
  EXPECT_TRUE(std::isinf(incompressible.bulk_modulus()));
  const ElastoViscoplasticModel m(
      Params{.shear_modulus = kG, .poisson_ratio = 0.25, .yield_stress = kTau, .plastic_viscosity = 1});
  EXPECT_NEAR(m.bulk_modulus(), 5.0 / 3.0 * kG, 1e-9 * kG);
  EXPECT_EQ(m.stress_memory(), &m);
}

// --- bad input, through the loader -------------------------------------------

const char* kScenario = R"([simulation]
dimension = 2
particle_spacing = "10 mm"
end_time = "1 s"
[solver]
scheme = "consistent"
[materials.clay]
model = "elasto_viscoplastic"
density = 1800
shear_modulus = "2 MPa"
yield_stress = "30 kPa"
plastic_viscosity = 1000
EXTRA
[[bodies]]
name = "block"
role = "fluid"
material = "clay"
shape = "box"
min = [0.1, 0.0]
max = [0.2, 0.1]
[[bodies]]
name = "tank"
role = "fixed_wall"
material = "clay"
shape = "box"
wall = "container"
open_faces = ["+y"]
min = [0.0, 0.0]
max = [0.4, 0.3]
)";

std::string error_of(const std::string& extra, const std::string& scheme = "consistent") {
  std::string text = kScenario;
  text.replace(text.find("EXTRA"), 5, extra);
  text.replace(text.find("\"consistent\""), 12, "\"" + scheme + "\"");
  try {
    load_scenario_text(text, "clay.toml", {});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expect_refused(const std::string& extra, const std::string& key, const std::string& range) {
  const std::string msg = error_of(extra);
  EXPECT_NE(msg.find(key), std::string::npos) << extra << " -> " << msg;
  EXPECT_NE(msg.find(range), std::string::npos) << extra << " -> " << msg;
  EXPECT_NE(msg.find("clay.toml"), std::string::npos) << msg;
}

TEST(ElastoViscoplastic, AValidSoilLoads) { EXPECT_EQ(error_of(""), ""); }

TEST(ElastoViscoplastic, BadInputIsRefusedNamingTheKeyAndTheRange) {
  expect_refused("poisson_ratio = 0.6", "poisson_ratio", "[0, 0.5]");
  expect_refused("poisson_ratio = -0.1", "poisson_ratio", "[0, 0.5]");
  expect_refused("remoulded_ratio = 0", "remoulded_ratio", "(0, 1]");
  expect_refused("remoulded_ratio = 1.5", "remoulded_ratio", "(0, 1]");
  expect_refused("remoulded_ratio = 0.5\nsoftening_strain = 0", "softening_strain", "> 0");
  expect_refused("remoulded_ratio = 0.5\nsoftening_strain = -1", "softening_strain", "> 0");
  expect_refused("remoulded_ratio = 0.5", "softening_strain", "xi_95 > 0");
  expect_refused("remoulded_ratio = 0.5\nsoftening_strain = 1e-4", "softening_strain", "below shear_modulus");
  expect_refused("criterion = \"tresca\"", "criterion", "von_mises_compression");
}

TEST(ElastoViscoplastic, ZeroOrNegativeModuliAreRefused) {
  for (const char* g : {"0", "-2e6"}) {
    std::string text = kScenario;
    text.replace(text.find("\"2 MPa\""), 7, g);
    text.replace(text.find("EXTRA"), 5, "");
    try {
      load_scenario_text(text, "clay.toml", {});
      ADD_FAILURE() << "shear_modulus = " << g << " was accepted";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("shear_modulus"), std::string::npos) << msg;
      EXPECT_NE(msg.find("allowed: (0, "), std::string::npos) << msg;
    }
  }
}

TEST(ElastoViscoplastic, TheClassicSchemeIsRefusedNamingTheOneThatCarriesIt) {
  const std::string msg = error_of("", "classic");
  EXPECT_NE(msg.find("needs [solver] scheme = \"consistent\""), std::string::npos) << msg;
}

}  // namespace
}  // namespace mpsoil
