#include "solver/surface_tension_settings.hpp"

namespace mpsoil {

using namespace params;
namespace u = units;

const Schema& surface_tension_schema() {
  static const Schema s{
      .name = "surface_tension",
      .doc =
          "Surface tension of the free surface (paper Eq. 2, the continuum-surface-force term sigma kappa "
          "delta n; solver/surface_tension.hpp): each fluid particle near the surface feels sigma kappa grad "
          "C / "
          "S, with C the smoothed fluid fraction, kappa the divergence of its outward normal and S the "
          "lattice "
          "integral of |grad C| across a flat surface. sigma is the particle's material's surface_tension. "
          "Interfaces between two fluids carry no tension.",
      .params = {
          boolean(
              "enabled", false,
              "apply surface tension to the materials with surface_tension > 0 (off by default: the presets "
              "carry the paper's sigma, and for soil the paper found it negligible)"),
          real("time_step_factor", u::kDimensionless, 1.0, between(0.01, 1.0),
               "the step stays below this times the capillary limit of Galusinski & Vigneaux (2008), "
               "(C2 tau_mu + sqrt((C2 tau_mu)^2 + 4 C1 tau_rho^2))/2 with tau_mu = eta l0/sigma, tau_rho = "
               "sqrt(rho l0^3/sigma), C1 = 0.01, C2 = 10 (viscosity damps the shortest capillary waves: a "
               "soil "
               "is not limited)"),
      }};
  return s;
}

SurfaceTensionSettings read_surface_tension_settings(const ParamValues& v) {
  return {.enabled = v.boolean("enabled"), .time_step_factor = v.real("time_step_factor")};
}

}  // namespace mpsoil
