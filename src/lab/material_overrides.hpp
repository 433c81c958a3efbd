#pragma once
// The keys of a lab test's section that override a parameter of the tested
// material ([uct] density = "1172 kg/m^3", plastic_viscosity = ...): the
// material's density and every real parameter of every material model,
// each as the model declares it (unit, range, search hint). So a new
// model's parameters can be set, swept and calibrated through any test's
// section with no change in lab/.
#include <string>
#include <vector>

#include "params/param_spec.hpp"

namespace mpsoil::lab {

// `material`: what the tested material is called in the docs ("soil").
std::vector<params::ParamSpec> material_override_params(const std::string& material);
const std::vector<std::string>& material_override_keys();

}  // namespace mpsoil::lab
