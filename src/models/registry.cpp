// The list of material models. Registration is explicit (not by static
// initialisers) so that a model in a static library is never dropped by the
// linker.
#include <array>

#include "models/bingham_biviscosity.hpp"
#include "models/elasto_viscoplastic.hpp"
#include "models/material_model.hpp"
#include "models/newtonian.hpp"

namespace mpsoil {

std::span<const ModelInfo> material_models() {
  static const std::array models = {
      ModelInfo{"newtonian", "Newtonian fluid (water)", &NewtonianModel::schema, &NewtonianModel::create},
      ModelInfo{"bingham", "Bingham fluid, bi-viscosity form (soil)", &BinghamBiviscosityModel::schema,
                &BinghamBiviscosityModel::create},
      ModelInfo{"elasto_viscoplastic", "Elasto-viscoplastic soil with strain softening (soil that fails)",
                &ElastoViscoplasticModel::schema, &ElastoViscoplasticModel::create},
  };
  return models;
}

const ModelInfo* find_material_model(std::string_view name) {
  for (const auto& m : material_models())
    if (m.name == name) return &m;
  return nullptr;
}

}  // namespace mpsoil
