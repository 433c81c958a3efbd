// Verification of the elasto-viscoplastic soil (issue 36 item 3, theory §2b)
// in the consistent scheme, on the homogeneous compression between
// frictionless plates without gravity, whose stress path is exact:
//  - elastic: the axial stress E ln(H0/H) of the hypoelastic (Jaumann) law,
//    E = 3 G incompressible in 3-D, 4 G in plane strain, 2 G (1 + nu) for a
//    compressible soil (nu = 0.3);
//  - elastic-perfectly-plastic: the plateau at the uniaxial strength of the
//    criterion, sqrt(3) tau_y (3-D, von_mises_shear), 2 tau_y (3-D,
//    von_mises_compression) and 2 tau_y (plane strain);
//  - softening: the homogeneous path of the overstress law with softening,
//    integrated to 1e-6 in strain.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "lab/uct/uct_run.hpp"
#include "verification_record.hpp"

namespace mpsoil::uct {
namespace {

constexpr double kG = 1e6, kTau = 20e3;
constexpr double kRate = 1.0 / 6000.0;  // 1 %/min

// A frictionless compression of a D 20 mm x H 40 mm specimen.
UctOutcome compress(int dim, double l0_mm, double end_strain, const std::string& soil, double dt_max = 0.0) {
  const std::string text = fmt::format(
      R"(
[uct]
dimension = {dim}
diameter = "20 mm"
height = "40 mm"
plate_diameter = "30 mm"
plate_thickness = "{t} mm"
particle_spacing = "{l0} mm"
material = "soil"
strain_rate = "1 %/min"
end_strain = {end}
plate_contact = "free_slip"
gravity = 0
{time_step}
[materials.soil]
model = "elasto_viscoplastic"
density = 1800
shear_modulus = {g}
yield_stress = {tau}
{soil}
)",
      fmt::arg("dim", dim), fmt::arg("t", 3 * l0_mm), fmt::arg("l0", l0_mm), fmt::arg("end", end_strain),
      fmt::arg("g", kG), fmt::arg("tau", kTau), fmt::arg("soil", soil),
      fmt::arg("time_step", dt_max > 0 ? fmt::format("[time_step]\ndt_max = {}", dt_max) : std::string()));
  const UctCase c = load_uct_text(text, "elastoplastic.toml", {});
  UctOutcome o = run_uct(c, UctRunOptions{});
  EXPECT_EQ(o.status, UctStatus::Completed) << o.message;
  return o;
}

double log_strain(double engineering) { return -std::log(1.0 - engineering); }

TEST(ElastoplasticVerification, HomogeneousElasticCompression) {
  struct Case {
    int dim;
    double nu;
    double modulus;  // the exact axial modulus
    const char* label;
  };
  const Case cases[] = {
      {3, 0.5, 3.0 * kG, "3-D, incompressible: E = 3 G"},
      {2, 0.5, 4.0 * kG, "plane strain, incompressible: E / (1 - nu^2) = 4 G"},
      {3, 0.3, 2.0 * kG * 1.3, "3-D, nu = 0.3: E = 2 G (1 + nu)"},
  };
  nlohmann::json rows = nlohmann::json::array();
  double worst = 0.0;
  for (const Case& k : cases) {
    const UctOutcome o = compress(k.dim, k.dim == 3 ? 2.5 : 2.0, 0.005,
                                  fmt::format("plastic_viscosity = 1000\npoisson_ratio = {}", k.nu));
    ASSERT_FALSE(o.rows.empty());
    const UctRow& r = o.rows.back();
    // The area correction assumes a constant volume; with nu < 0.5 the
    // nominal stress is the one that tracks the axial stress to O((1 - 2 nu) eps).
    const double stress = k.nu < 0.5 ? r.stress_nominal : r.stress;
    const double exact = k.modulus * log_strain(r.strain);
    const double err = std::abs(stress - exact) / exact;
    EXPECT_LT(err, 0.02) << k.label << ": " << stress << " vs " << exact;
    worst = std::max(worst, err);
    rows.push_back({{"case", k.label},
                    {"strain", r.strain},
                    {"stress [Pa]", stress},
                    {"exact [Pa]", exact},
                    {"error", err},
                    {"fluid fraction", r.fluid_fraction}});
  }
  testing::record_verification(
      "elastoplastic_elastic_compression",
      {{"title", "Elasto-viscoplastic soil: homogeneous elastic compression (consistent scheme)"},
       {"quantity", "axial stress at 0.5 % strain, frictionless plates, no gravity, D 20 mm x H 40 mm"},
       {"measured", fmt::format("worst relative error {:.3g}", worst)},
       {"exact", "E ln(H0/H): E = 3 G (3-D), 4 G (plane strain), 2 G (1 + nu) (nu = 0.3)"},
       {"error", worst},
       {"tolerance", 0.02},
       {"passed", worst < 0.02},
       {"notes",
        "G = 1 MPa, tau_y = 20 kPa (not reached), 1 %/min, 100 steps; l0 = 2.5 mm (3-D), 2 mm (2-D). The "
        "incompressible cases compare the area-corrected stress, the compressible one the nominal stress."},
       {"columns", {"case", "strain", "stress [Pa]", "exact [Pa]", "error", "fluid fraction"}},
       {"table", rows}});
}

TEST(ElastoplasticVerification, ElasticPerfectlyPlasticPlateau) {
  struct Case {
    int dim;
    const char* criterion;
    double strength;
    const char* label;
  };
  const Case cases[] = {
      {3, "von_mises_shear", std::sqrt(3.0) * kTau, "3-D, von_mises_shear: sqrt(3) tau_y"},
      {3, "von_mises_compression", 2.0 * kTau, "3-D, von_mises_compression: 2 tau_y"},
      {2, "von_mises_shear", 2.0 * kTau, "plane strain, von_mises_shear: 2 tau_y"},
  };
  nlohmann::json rows = nlohmann::json::array();
  double worst = 0.0;
  for (const Case& k : cases) {
    // eta_p = 1 Pa*s: the overstress eta_p gamma_dot is 1e-8 of tau_y.
    const UctOutcome o = compress(k.dim, k.dim == 3 ? 2.5 : 2.0, 0.04,
                                  fmt::format("plastic_viscosity = 1\ncriterion = \"{}\"", k.criterion));
    ASSERT_FALSE(o.rows.empty());
    const UctRow& r = o.rows.back();
    const double err = std::abs(r.stress - k.strength) / k.strength;
    EXPECT_LT(err, 0.03) << k.label << ": " << r.stress << " vs " << k.strength;
    // The whole specimen yields. At the plateau a particle sits on the yield
    // surface, and a step that unloads it a little counts it elastic, so the
    // share of the last step alone scatters (0.83 - 0.98 in 2-D).
    double most_yielded = 0.0;
    for (const UctRow& row : o.rows) most_yielded = std::max(most_yielded, row.fluid_fraction);
    EXPECT_GT(most_yielded, 0.95) << k.label << ": the whole specimen yields";
    worst = std::max(worst, err);
    rows.push_back({{"case", k.label},
                    {"strain", r.strain},
                    {"stress [Pa]", r.stress},
                    {"exact [Pa]", k.strength},
                    {"error", err},
                    {"fluid fraction", r.fluid_fraction},
                    {"largest fluid fraction", most_yielded}});
  }
  testing::record_verification(
      "elastoplastic_plateau",
      {{"title", "Elasto-viscoplastic soil: elastic-perfectly-plastic plateau (consistent scheme)"},
       {"quantity", "area-corrected axial stress at 4 % strain (yield at 1.0 - 1.3 %), frictionless plates"},
       {"measured", fmt::format("worst relative error {:.3g}", worst)},
       {"exact",
        "the uniaxial strength of the criterion: sqrt(3) tau_y or 2 tau_y (3-D), 2 tau_y (plane "
        "strain, von Mises)"},
       {"error", worst},
       {"tolerance", 0.03},
       {"passed", worst < 0.03},
       {"notes",
        "G = 1 MPa, tau_y = 20 kPa, eta_p = 1 Pa*s, no softening, 1 %/min, 100 steps. The fluid "
        "fraction is the share of particles that yielded in the last step, the largest that over "
        "the run."},
       {"columns",
        {"case", "strain", "stress [Pa]", "exact [Pa]", "error", "fluid fraction", "largest fluid fraction"}},
       {"table", rows}});
}

// The homogeneous plane-strain path of the overstress law with softening:
// q = 2 s, s = sqrt(J2), elastic q = 4 G eps_e, plastic shear strain
// xi = 2 eps_p, s - k(xi) = eta_p dxi/dt; at a constant plate speed the
// log strain rate is kRate / (1 - e). Forward Euler in steps of 1e-6 of
// strain (the law's own time scale eta_p/G is 30 s, 1e-3 of strain).
double homogeneous_softening_stress(double engineering, double eta, double d_rem, double xi95) {
  const double target = log_strain(engineering), h = 1e-6;
  auto k = [&](double xi) { return (d_rem + (1 - d_rem) * std::exp(-3 * xi / xi95)) * kTau; };
  double q = 0.0, xi = 0.0;
  for (double eps = 0.0; eps < target; eps += h) {
    const double e = 1.0 - std::exp(-eps);
    const double dt = h * (1.0 - e) / kRate;
    const double gamma_p = std::max(0.0, (q / 2.0 - k(xi)) / eta);
    q += 4.0 * kG * (h - gamma_p / 2.0 * dt);
    xi += gamma_p * dt;
  }
  return q;
}

// The same path without viscosity: q = 2 k(2 (eps - q / (4 G))), by bisection.
double rate_independent_softening_stress(double engineering, double d_rem, double xi95) {
  const double eps = log_strain(engineering);
  if (4.0 * kG * eps <= 2.0 * kTau) return 4.0 * kG * eps;
  double lo = 0.0, hi = 2.0 * kTau;
  for (int it = 0; it < 200; ++it) {
    const double q = 0.5 * (lo + hi);
    const double xi = 2.0 * (eps - q / (4.0 * kG));
    const double k = (d_rem + (1 - d_rem) * std::exp(-3 * xi / xi95)) * kTau;
    (q > 2.0 * k ? hi : lo) = q;
  }
  return 0.5 * (lo + hi);
}

TEST(ElastoplasticVerification, SofteningAlongTheHomogeneousPath) {
  // eta_p = 3e7 Pa*s makes the overstress (about 10 kPa at this rate) rise
  // faster than the softening falls, so the specimen stays homogeneous; a
  // rate-independent softening specimen localises into a shear band (row
  // "eta_p = 1000", recorded, not compared: no homogeneous path exists).
  const double d_rem = 0.4, xi95 = 0.1;
  nlohmann::json rows = nlohmann::json::array();
  double worst = 0.0, peak = 0.0;
  const std::string soil = fmt::format("remoulded_ratio = {}\nsoftening_strain = {}\n", d_rem, xi95);
  const UctOutcome o = compress(2, 2.0, 0.10, soil + "plastic_viscosity = 3e7", 1.2);
  ASSERT_GT(o.rows.size(), 400u);
  for (std::size_t i = 1; i < o.rows.size(); ++i) peak = std::max(peak, o.rows[i].stress);
  for (std::size_t i = 1; i < o.rows.size(); ++i) {
    const UctRow& r = o.rows[i];
    const double exact = homogeneous_softening_stress(r.strain, 3e7, d_rem, xi95);
    const double err = std::abs(r.stress - exact) / peak;
    worst = std::max(worst, err);
    if (i % 50 == 0)
      rows.push_back({{"strain", r.strain},
                      {"stress [Pa]", r.stress},
                      {"homogeneous path [Pa]", exact},
                      {"error / peak", err},
                      {"fluid fraction", r.fluid_fraction}});
  }
  EXPECT_LT(worst, 0.05);
  const double end_exact = homogeneous_softening_stress(o.rows.back().strain, 3e7, d_rem, xi95);
  // The path softens: at 10 % strain the stress is well below its peak.
  EXPECT_LT(end_exact, 0.8 * peak);
  const UctOutcome band = compress(2, 2.0, 0.10, soil + "plastic_viscosity = 1000", 1.2);
  ASSERT_FALSE(band.rows.empty());
  double band_fraction = 0.0, band_deviation = 0.0;
  for (const UctRow& r : band.rows) {
    band_fraction = std::max(band_fraction, r.fluid_fraction);
    band_deviation = std::max(band_deviation,
                              std::abs(r.stress - rate_independent_softening_stress(r.strain, d_rem, xi95)));
  }
  testing::record_verification(
      "elastoplastic_softening",
      {{"title", "Elasto-viscoplastic soil: softening along the homogeneous path (consistent scheme)"},
       {"quantity", "area-corrected axial stress to 10 % strain, plane strain, frictionless plates"},
       {"measured", fmt::format("largest deviation {:.3g} of the peak {:.4g} Pa", worst, peak)},
       {"exact", "the homogeneous path of the overstress law with softening, integrated in steps of 1e-6"},
       {"error", worst},
       {"tolerance", "0.05 of the peak stress at every step"},
       {"passed", worst < 0.05},
       {"notes",
        fmt::format(
            "G = 1 MPa, tau_y = 20 kPa, d_rem = 0.4, xi_95 = 0.1, eta_p = 3e7 Pa*s, l0 = 2 mm, 1 %/min, 500 "
            "steps. With eta_p = 1000 Pa*s (rate independent) the same specimen localises: at most {:.0f} % "
            "of it yields, its stress falls faster than the homogeneous rate-independent path (by up to "
            "{:.0f} % of that path's peak 2 tau_y) and meets it at the remoulded strength ({:.4g} Pa against "
            "{:.4g} Pa at 10 % strain). A softening band has no length of its own in this model, so its "
            "width follows the particle size (docs/theory.md §2b).",
            100.0 * band_fraction, 100.0 * band_deviation / (2.0 * kTau), band.rows.back().stress,
            rate_independent_softening_stress(band.rows.back().strain, d_rem, xi95))},
       {"columns", {"strain", "stress [Pa]", "homogeneous path [Pa]", "error / peak", "fluid fraction"}},
       {"table", rows}});
}

}  // namespace
}  // namespace mpsoil::uct
