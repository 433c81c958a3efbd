#include "lab/calibration/free_parameters.hpp"

#include <cmath>

#include "models/material_model.hpp"
#include "scenario/schema.hpp"

namespace mpsoil::calibration {

double FreeParameter::to_search(double v) const { return log_scale ? std::log(v) : v; }
double FreeParameter::from_search(double s) const { return log_scale ? std::exp(s) : s; }

namespace {
void add_searchable(const params::Schema& schema, std::vector<Calibratable>& list) {
  for (const params::ParamSpec& p : schema.params) {
    if (!p.search) continue;
    bool known = false;
    for (const Calibratable& c : list) known = known || c.name == p.key;
    if (known) continue;  // two models with one parameter name share its hint (the first model's)
    const params::SearchHint& h = *p.search;
    list.push_back(
        {p.key, h.lower, h.upper, h.log_scale, h.unit, h.unit_scale, h.strength_exponent, h.identified_by});
  }
}
}  // namespace

const std::vector<Calibratable>& calibratable_parameters() {
  // Whatever the material models declare with a search hint, model by
  // model in the order of the registry, then the keys every material has:
  // a new model's parameters are calibratable without a change here.
  static const std::vector<Calibratable> list = [] {
    std::vector<Calibratable> all;
    for (const ModelInfo& model : material_models()) add_searchable(model.schema(), all);
    add_searchable(scenario_schema::material_common(), all);
    return all;
  }();
  return list;
}

const Calibratable* find_calibratable(const std::string& name, std::string_view model) {
  // Per model: its own hints, then the keys every material has.
  static const std::vector<std::pair<std::string, std::vector<Calibratable>>> per_model = [] {
    std::vector<std::pair<std::string, std::vector<Calibratable>>> all;
    for (const ModelInfo& m : material_models()) {
      std::vector<Calibratable> list;
      add_searchable(m.schema(), list);
      add_searchable(scenario_schema::material_common(), list);
      all.emplace_back(m.name, std::move(list));
    }
    return all;
  }();
  for (const auto& [model_name, list] : per_model)
    if (model_name == model) {
      for (const Calibratable& c : list)
        if (c.name == name) return &c;
      return nullptr;
    }
  for (const Calibratable& c : calibratable_parameters())
    if (c.name == name) return &c;
  return nullptr;
}

std::vector<std::string> calibratable_names() {
  std::vector<std::string> names;
  for (const Calibratable& c : calibratable_parameters()) names.push_back(c.name);
  return names;
}

}  // namespace mpsoil::calibration
