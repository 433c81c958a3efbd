#pragma once
// A material of a scenario after loading: its model, chosen by name, with
// the model's own parameters and the instance made from them.
#include <memory>
#include <string>

#include "core/error.hpp"
#include "models/material_model.hpp"
#include "params/param_values.hpp"

namespace mpsoil {

struct MaterialSpec {
  std::string name;
  std::string model;                 // registered model name, e.g. "newtonian"
  double density = 0.0;              // [kg/m^3]
  double surface_tension = 0.0;      // [N/m]
  params::ParamValues model_params;  // the model's own parameters
  std::shared_ptr<const MaterialModel> instance;
  SourceLocation where;
  // A material taken from a material file (`from`): the file, and the
  // scheme it was calibrated under (empty: not a calibrated material).
  std::string from_file;
  std::string calibrated_scheme;
  bool calibration_converged = true;  // [calibrated] converged of the file
};

}  // namespace mpsoil
