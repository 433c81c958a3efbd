#pragma once
// Constitutive models, one file per model, chosen by name per material in
// the scenario (SPlisHSPlasH style). Each model declares its parameters once
// in a Schema; parsing, validation, defaults and docs all come from it.
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "params/param_values.hpp"

namespace mpsoil {
class StressMemoryModel;
}

namespace mpsoil {

// Which branch of its law a particle of a material follows at a shear rate:
// Newtonian materials have one; the bi-viscosity Bingham model has a rigid
// (below the critical shear rate) and a fluid (yielded) state.
enum class FlowState : std::uint8_t { Newtonian = 0, Rigid = 1, Fluid = 2 };

// The viscous response of a material: apparent viscosity as a function of
// the shear-rate magnitude gamma_dot = sqrt(2 D:D) (theory §2).
class MaterialModel {
 public:
  virtual ~MaterialModel() = default;
  virtual std::string_view name() const = 0;
  // Apparent dynamic viscosity [Pa*s] at the given shear rate [1/s].
  virtual double viscosity(double shear_rate) const = 0;
  // The largest viscosity the model can return; bounds the explicit step.
  virtual double max_viscosity() const = 0;
  // Whether the viscosity depends on the shear rate (the solver then
  // computes the strain rate of every particle each step).
  virtual bool shear_dependent() const { return false; }
  virtual FlowState state(double /*shear_rate*/) const { return FlowState::Newtonian; }
  // A model with an elastic stress memory (models/stress_memory.hpp), or
  // null: then viscosity() is its whole law.
  virtual const StressMemoryModel* stress_memory() const { return nullptr; }
};

struct ModelInfo {
  std::string name;
  std::string doc;
  const params::Schema& (*schema)();
  std::unique_ptr<MaterialModel> (*create)(const params::ParamValues&);
};

// Every model compiled in; the order is the order of the docs.
std::span<const ModelInfo> material_models();
const ModelInfo* find_material_model(std::string_view name);

}  // namespace mpsoil
