#include "models/newtonian.hpp"

namespace mpsoil {

const params::Schema& NewtonianModel::schema() {
  static const params::Schema s{
      .name = "newtonian",
      .doc = "Newtonian fluid with constant dynamic viscosity.",
      .params = {params::real("viscosity", units::kViscosity, 1.0e-3, params::kViscosityRange,
                              "dynamic viscosity eta (water at 20 °C: 1.0e-3 Pa*s)")}};
  return s;
}

std::unique_ptr<MaterialModel> NewtonianModel::create(const params::ParamValues& values) {
  return std::make_unique<NewtonianModel>(values.real("viscosity"));
}

}  // namespace mpsoil
