#include "models/newtonian.hpp"

namespace mpsoil {

const params::Schema& NewtonianModel::schema() {
  static const params::Schema s{
      .name = "newtonian",
      .doc = "Newtonian fluid with constant dynamic viscosity.",
      // A calibration searches it over the viscous fluids of practice, from
      // water to pastes; a loading at a given rate meets a stress ~ eta.
      .params = {
          params::with_search(params::real("viscosity", units::kViscosity, 1.0e-3, params::kViscosityRange,
                                           "dynamic viscosity eta (water at 20 °C: 1.0e-3 Pa*s)"),
                              {.lower = 1e-3,
                               .upper = 1e5,
                               .log_scale = true,
                               .strength_exponent = 1.0,
                               .unit = "Pa·s",
                               .identified_by = "any test at a known rate (a UCT curve or a flow time)"})}};
  return s;
}

std::unique_ptr<MaterialModel> NewtonianModel::create(const params::ParamValues& values) {
  return std::make_unique<NewtonianModel>(values.real("viscosity"));
}

}  // namespace mpsoil
