#include "lab/calibration/free_parameters.hpp"

namespace mpsoil::calibration {

const std::vector<Calibratable>& calibratable_parameters() {
  // Default bounds: wide enough for the soils of the paper and of JIS
  // practice (q_u of a few kPa to a few hundred), narrow enough that a
  // bracketing search needs few trials. Exponents: in the rigid state the
  // soil's viscosity is eta_p (1 + 1/(2 C_y)), so q_u ~ eta_p and ~ 1/C_y
  // (for small C_y); tau_y sets the stress of the fluid state, q_u ~ tau_y;
  // density barely matters (paper Table 2), so it has no law.
  static const std::vector<Calibratable> list{
      {"plastic_viscosity", 1e3, 1e5, true, "Pa*s", 1.0, 1.0},
      {"yield_parameter", 1e-6, 1e-2, true, "", 1.0, -1.0},
      {"yield_stress", 1e4, 3e5, true, "kPa", 1e-3, 1.0},
      {"density", 500.0, 2500.0, false, "kg/m^3", 1.0, 0.0},
  };
  return list;
}

const Calibratable* find_calibratable(const std::string& name) {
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
