#include "models/bingham_biviscosity.hpp"

namespace mpsoil {

BinghamBiviscosityModel::BinghamBiviscosityModel(double yield_stress, double plastic_viscosity,
                                                 double yield_parameter)
    : yield_stress_(yield_stress),
      plastic_viscosity_(plastic_viscosity),
      critical_shear_rate_(2.0 * yield_parameter * yield_stress / plastic_viscosity),
      rigid_viscosity_(plastic_viscosity + yield_stress / critical_shear_rate_) {}

double BinghamBiviscosityModel::viscosity(double shear_rate) const {
  if (shear_rate < critical_shear_rate_) return rigid_viscosity_;
  return plastic_viscosity_ + yield_stress_ / shear_rate;
}

FlowState BinghamBiviscosityModel::state(double shear_rate) const {
  return shear_rate < critical_shear_rate_ ? FlowState::Rigid : FlowState::Fluid;
}

const params::Schema& BinghamBiviscosityModel::schema() {
  // No defaults: a soil without its three primary parameters is an input
  // error, never a silent guess (the preset 'ground' gives the paper's).
  // Search intervals of a calibration: wide enough for the soils of the
  // paper and of JIS practice (q_u of a few kPa to a few hundred), narrow
  // enough that a bracketing search needs few trials. Strength laws: in the
  // rigid state the soil's viscosity is eta_p (1 + 1/(2 C_y)), so q_u ~ eta_p
  // and ~ 1/C_y (for small C_y); tau_y sets the stress of the fluid state,
  // q_u ~ tau_y.
  static const params::Schema s{
      .name = "bingham",
      .doc =
          "Bingham fluid, bi-viscosity form (paper Eqs. 9-11; docs/theory.md §2): critical shear rate "
          "gamma_c = 2 C_y tau_y / eta_p; fluid state (gamma >= gamma_c) eta = eta_p + tau_y/gamma; rigid "
          "state "
          "eta_r = eta_p (1 + 1/(2 C_y)).",
      .params = {
          params::with_search(
              params::real("yield_stress", units::kPressure, std::nullopt, params::kStressRange,
                           "yield value tau_y (paper Table 1 ground: 60 kPa)"),
              {.lower = 1e4,
               .upper = 3e5,
               .log_scale = true,
               .strength_exponent = 1.0,
               .unit = "kPa",
               .unit_scale = 1e-3,
               .identified_by = "a slump test, or a UCT fast enough that the specimen yields "
                                "(docs/rate-dependence.md)"}),
          params::with_search(
              params::real("plastic_viscosity", units::kViscosity, std::nullopt, params::kViscosityRange,
                           "plastic viscosity eta_p (paper Table 1 ground: 17000 Pa*s)"),
              {.lower = 1e3,
               .upper = 1e5,
               .log_scale = true,
               .strength_exponent = 1.0,
               .unit = "Pa·s",
               .identified_by = "UCTs at two or more rates at which the specimen flows (its share of q_u "
                                "is small: rates well above the critical one), or a slump's time to rest"}),
          params::with_search(params::real("yield_parameter", units::kDimensionless, std::nullopt,
                                           params::Range{.min = 0.0, .max = 1.0, .min_inclusive = false},
                                           "yield parameter C_y: the rigid state is 1 + 1/(2 C_y) times as "
                                           "viscous as eta_p (paper Table 1 ground: 1e-4)"),
                              {.lower = 1e-6,
                               .upper = 1e-2,
                               .log_scale = true,
                               .strength_exponent = -1.0,
                               .identified_by = "a UCT slow enough that the specimen stays rigid (it fixes "
                                                "eta_r = eta_p (1 + 1/(2 C_y))), with eta_p known"})}};
  return s;
}

std::unique_ptr<MaterialModel> BinghamBiviscosityModel::create(const params::ParamValues& values) {
  return std::make_unique<BinghamBiviscosityModel>(
      values.real("yield_stress"), values.real("plastic_viscosity"), values.real("yield_parameter"));
}

}  // namespace mpsoil
