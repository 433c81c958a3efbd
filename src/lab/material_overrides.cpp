#include "lab/material_overrides.hpp"

#include <fmt/format.h>

#include "models/material_model.hpp"
#include "scenario/schema.hpp"

namespace mpsoil::lab {

std::vector<params::ParamSpec> material_override_params(const std::string& material) {
  // The material's density, then every real parameter of every model; only
  // the doc says what the key overrides.
  std::vector<params::ParamSpec> out;
  const auto add = [&](params::ParamSpec p, const std::string& owner) {
    if (p.kind != params::Kind::Real) return;
    for (const params::ParamSpec& q : out)
      if (q.key == p.key) return;
    p.doc =
        fmt::format("overrides the {}'s value; {}", material, owner.empty() ? p.doc : owner + ": " + p.doc);
    p.value.reset();
    p.value_2d.reset();
    out.push_back(params::with_default_note(std::move(p), "the material's"));
  };
  add(*scenario_schema::material_common().find("density"), "");
  for (const ModelInfo& model : material_models())
    for (const params::ParamSpec& p : model.schema().params) add(p, "model " + model.name);
  return out;
}

const std::vector<std::string>& material_override_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const params::ParamSpec& p : material_override_params("material")) k.push_back(p.key);
    return k;
  }();
  return keys;
}

}  // namespace mpsoil::lab
