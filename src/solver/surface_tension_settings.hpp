#pragma once
// The settings of surface tension (solver/surface_tension.hpp), declared
// where they are used: the section [surface_tension]; sigma is per material.
#include "params/param_spec.hpp"
#include "params/param_values.hpp"

namespace mpsoil {

struct SurfaceTensionSettings {
  bool enabled{};
  double time_step_factor{};  // of the capillary limit (solver/surface_tension.hpp)
};

const params::Schema& surface_tension_schema();
SurfaceTensionSettings read_surface_tension_settings(const params::ParamValues& section);

}  // namespace mpsoil
