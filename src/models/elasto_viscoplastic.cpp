#include "models/elasto_viscoplastic.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "core/error.hpp"

namespace mpsoil {

namespace {
constexpr const char* kShearCriterion = "von_mises_shear";
constexpr const char* kCompressionCriterion = "von_mises_compression";
// The viscosity a flowing particle cannot exceed in the explicit bound: the
// Bingham viscosity at a shear rate of 1e-6 1/s (a creeping flow).
constexpr double kSlowestFlow = 1e-6;
}  // namespace

ElastoViscoplasticModel::ElastoViscoplasticModel(const Parameters& p)
    : p_(p), peak_(p.compression_convention ? 2.0 * p.yield_stress / std::sqrt(3.0) : p.yield_stress) {}

double ElastoViscoplasticModel::viscosity(double shear_rate) const {
  return p_.plastic_viscosity + yield_stress_at(0.0) / std::max(shear_rate, kSlowestFlow);
}

double ElastoViscoplasticModel::max_viscosity() const { return viscosity(kSlowestFlow); }

double ElastoViscoplasticModel::bulk_modulus() const {
  // nu = 0.5 is the incompressible limit: the pressure is a constraint.
  if (p_.poisson_ratio >= 0.5) return std::numeric_limits<double>::infinity();
  return 2.0 * p_.shear_modulus * (1.0 + p_.poisson_ratio) / (3.0 * (1.0 - 2.0 * p_.poisson_ratio));
}

double ElastoViscoplasticModel::yield_stress_at(double xi) const {
  if (p_.remoulded_ratio >= 1.0) return peak_;
  const double d = p_.remoulded_ratio;
  return (d + (1.0 - d) * std::exp(-3.0 * xi / p_.softening_strain)) * peak_;
}

StressUpdate ElastoViscoplasticModel::return_map(const SymTensor& trial, double xi, double dt) const {
  StressUpdate out{trial, xi, 1.0};
  const double tau_trial = equivalent_shear(trial);
  if (tau_trial <= yield_stress_at(xi)) return out;
  // Backward Euler of the overstress law: the plastic strain of the step is
  // dxi = (tau* - tau)/G (the trial's excess, relaxed elastically) and also
  // dt (tau - k(xi + dxi))/eta_p (Bingham). h(tau) = 0 below combines them;
  // h(0) < 0 < h(tau*), and h rises while the softening modulus |dk/dxi|
  // stays below G + eta_p/dt, so the root is bracketed and unique.
  const double g = p_.shear_modulus, eta = p_.plastic_viscosity;
  auto h = [&](double tau) {
    const double dxi = (tau_trial - tau) / g;
    return dt * (tau - yield_stress_at(xi + dxi)) - eta * dxi;
  };
  double lo = 0.0, hi = tau_trial;
  double tau = std::clamp(yield_stress_at(xi), lo, hi);
  for (int it = 0; it < 100; ++it) {
    const double f = h(tau);
    if (f > 0.0)
      hi = tau;
    else
      lo = tau;
    // Newton with a difference slope, kept inside the bracket.
    const double step = 1e-7 * std::max(tau_trial, 1.0);
    const double slope = (h(std::min(tau + step, tau_trial)) - f) / (std::min(tau + step, tau_trial) - tau);
    double next = slope > 0.0 ? tau - f / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - tau) <= 1e-13 * tau_trial || hi - lo <= 1e-13 * tau_trial) {
      tau = next;
      break;
    }
    tau = next;
  }
  const double ratio = tau / tau_trial;
  for (double& c : out.stress) c *= ratio;
  out.plastic_strain = xi + (tau_trial - tau) / g;
  out.elastic_ratio = ratio;
  return out;
}

const params::Schema& ElastoViscoplasticModel::schema() {
  // Search intervals of a calibration: the soft and stiff clays of the
  // paper's two benchmark soils (E50 of a few hundred kPa to tens of MPa).
  // Strength laws for the bracketing search: q_u ~ yield_stress; the
  // stiffness sets E50 and eps_f, not q_u (exponent 0).
  static const params::Schema s{
      .name = "elasto_viscoplastic",
      .doc =
          "Elasto-viscoplastic soil with strain softening (docs/theory.md §2b): elastic below the von "
          "Mises yield surface sqrt(J2) = k(xi) (shear modulus G, Jaumann rate), the Bingham law "
          "sqrt(J2) = k + eta_p gamma_dot_p beyond it, and k(xi) = [d_rem + (1 - d_rem) exp(-3 xi / "
          "xi_95)] k_peak (Einav & Randolph 2005). Needs [solver] scheme = \"consistent\".",
      .params = {
          params::with_search(
              params::real("shear_modulus", units::kPressure, std::nullopt, params::kStressRange,
                           "elastic shear modulus G; Young's modulus E = 2 G (1 + nu), 3 G when "
                           "incompressible"),
              {.lower = 1e5,
               .upper = 1e8,
               .log_scale = true,
               .strength_exponent = 0.0,
               .unit = "MPa",
               .unit_scale = 1e-6,
               .identified_by = "the rise of a UCT curve (E50 = 3 G when incompressible), or eps_f "
                                "with q_u"}),
          params::real("poisson_ratio", units::kDimensionless, 0.5, params::between(0.0, 0.5),
                       "Poisson's ratio nu: 0.5 is incompressible (the undrained soil; the pressure is "
                       "solved for), below it the bulk modulus K = 2 G (1 + nu) / (3 (1 - 2 nu)) sets "
                       "the pressure"),
          params::with_search(
              params::real("yield_stress", units::kPressure, std::nullopt, params::kStressRange,
                           "peak yield stress tau_y, in the convention of `criterion`"),
              {.lower = 1e3,
               .upper = 3e5,
               .log_scale = true,
               .strength_exponent = 1.0,
               .unit = "kPa",
               .unit_scale = 1e-3,
               .identified_by = "the peak of a UCT (q_u = sqrt(3) tau_y or 2 tau_y, see criterion)"}),
          params::with_search(
              params::real("plastic_viscosity", units::kViscosity, std::nullopt, params::kViscosityRange,
                           "plastic viscosity eta_p of the flowing state (the bingham model's)"),
              {.lower = 1e1,
               .upper = 1e5,
               .log_scale = true,
               .strength_exponent = 0.0,
               .unit = "Pa·s",
               .identified_by = "a test in which the failed soil flows (a slump's time to rest, UCTs "
                                "at rates where eta_p gamma_dot is not small against tau_y)"}),
          params::with_search(
              params::real("remoulded_ratio", units::kDimensionless, 1.0,
                           params::Range{.min = 0.0, .max = 1.0, .min_inclusive = false},
                           "d_rem: the remoulded yield stress over the peak (the inverse of the "
                           "sensitivity St); 1: no softening"),
              {.lower = 0.05,
               .upper = 1.0,
               .log_scale = false,
               .strength_exponent = 0.0,
               .identified_by = "the post-peak branch of a UCT curve (its stress at large strain)"}),
          params::with_search(
              params::with_default_note(
                  params::real("softening_strain", units::kDimensionless, std::nullopt,
                               params::greater_than(0.0),
                               "xi_95: the accumulated plastic shear strain at which the yield stress "
                               "has lost 95 % of its way to the remoulded value"),
                  "none; needed when remoulded_ratio < 1"),
              {.lower = 1e-3,
               .upper = 10.0,
               .log_scale = true,
               .strength_exponent = 0.0,
               .identified_by = "the post-peak slope of a UCT curve"}),
          params::choice("criterion", std::string(kShearCriterion), {kShearCriterion, kCompressionCriterion},
                         "what yield_stress means: \"von_mises_shear\", the von Mises strength in simple "
                         "shear, sqrt(J2) <= tau_y, as in the bingham model (UCT q_u = sqrt(3) tau_y in "
                         "3-D, 2 tau_y in plane strain); \"von_mises_compression\", von Mises matched to "
                         "Tresca in triaxial compression, sqrt(3 J2) <= 2 tau_y, so that tau_y is the "
                         "undrained shear strength s_u = q_u / 2 of the 3-D UCT")}};
  return s;
}

std::unique_ptr<MaterialModel> ElastoViscoplasticModel::create(const params::ParamValues& values) {
  Parameters p;
  p.shear_modulus = values.real("shear_modulus");
  p.poisson_ratio = values.real("poisson_ratio");
  p.yield_stress = values.real("yield_stress");
  p.plastic_viscosity = values.real("plastic_viscosity");
  p.remoulded_ratio = values.real("remoulded_ratio");
  p.compression_convention = values.string("criterion") == kCompressionCriterion;
  if (values.has("softening_strain")) {
    p.softening_strain = values.real("softening_strain");
  } else if (p.remoulded_ratio < 1.0) {
    throw InputError(values.where("remoulded_ratio"),
                     fmt::format("remoulded_ratio = {:g} softens the soil, which needs softening_strain "
                                 "(xi_95 > 0, the plastic shear strain of 95 % softening); add it, or set "
                                 "remoulded_ratio = 1 for no softening",
                                 p.remoulded_ratio));
  }
  // The softening may not outrun the elastic unloading: |dk/dxi| at the
  // peak is 3 (1 - d_rem) k_peak / xi_95; beyond G the stress of a
  // rate-independent soil would have to fall faster than it can unload
  // (a snap-back), and the return map has no unique root.
  auto model = std::make_unique<ElastoViscoplasticModel>(p);
  const double slope = 3.0 * (1.0 - p.remoulded_ratio) * model->peak_shear_yield() / p.softening_strain;
  if (p.remoulded_ratio < 1.0 && !(slope < p.shear_modulus))
    throw InputError(
        values.where("softening_strain"),
        fmt::format("softening_strain = {:g} softens faster than the soil unloads: the "
                    "softening modulus 3 (1 - remoulded_ratio) k_peak / xi_95 = {:.4g} Pa must "
                    "be below shear_modulus = {:.4g} Pa; use softening_strain > {:.3g}",
                    p.softening_strain, slope, p.shear_modulus,
                    3.0 * (1.0 - p.remoulded_ratio) * model->peak_shear_yield() / p.shear_modulus));
  return model;
}

}  // namespace mpsoil
