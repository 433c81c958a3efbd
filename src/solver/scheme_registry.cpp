// The list of solver schemes. Registration is explicit (not by static
// initialisers) so that a scheme in a static library is never dropped by
// the linker, as for the material models (models/registry.cpp).
#include <array>

#include "solver/classic/classic_scheme.hpp"
#include "solver/consistent/consistent_scheme.hpp"
#include "solver/scheme.hpp"

namespace mpsoil {

namespace {
std::vector<const params::Schema*> consistent_sections() { return {&consistent_schema()}; }
}  // namespace

std::span<const SchemeInfo> solver_schemes() {
  static const std::array schemes = {
      SchemeInfo{
          .name = "classic",
          .doc = "semi-implicit MPS as in Koshizuka & Oka (1996) and the paper's MPS-CAE (pressure Poisson "
                 "equation, Laplacian viscosity, p = 0 at the free surface)",
          .sections = &classic_sections,
          .create = &ClassicScheme::create,
          .surface_tension = false,
          .inflow = true,
          .stress_memory = false},
      SchemeInfo{
          .name = "consistent",
          .doc = "one implicit, coupled velocity-pressure solve per step in the energy form, with the full "
                 "viscous stress 2 eta D, a traction-free surface and wall forces as exact reactions "
                 "(needed for viscous soil, see docs/VERIFICATION.md)",
          .sections = &consistent_sections,
          .create = &ConsistentScheme::create,
          .surface_tension = true,
          .inflow = true,
          .stress_memory = true},
  };
  return schemes;
}

const SchemeInfo* find_solver_scheme(std::string_view name) {
  for (const auto& s : solver_schemes())
    if (s.name == name) return &s;
  return nullptr;
}

std::vector<std::string> solver_scheme_names() {
  std::vector<std::string> names;
  for (const auto& s : solver_schemes()) names.push_back(s.name);
  return names;
}

std::string schemes_supporting(bool SchemeInfo::*feature) {
  std::string names;
  for (const SchemeInfo& info : solver_schemes())
    if (info.*feature) names += (names.empty() ? "\"" : " or \"") + info.name + "\"";
  return names;
}

bool continue_on_failure(const params::Sections& sections) {
  return params::section(sections, "pressure").string("on_failure") == "continue";
}

}  // namespace mpsoil
