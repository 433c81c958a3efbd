#include "solver/consistent/consistent_settings.hpp"

namespace mpsoil {

using namespace params;
namespace u = units;

const Schema& consistent_schema() {
  static const Schema s{
      .name = "consistent",
      .doc =
          "The consistent scheme (solver.scheme = \"consistent\"): one implicit, coupled velocity-pressure "
          "solve per step (an augmented-Lagrangian Uzawa iteration around block-Jacobi CG velocity solves). "
          "Where the fluid's inertia rho l0^2/dt is not negligible against its viscosity (water, a "
          "flowing soil), each pressure update adds a pressure-Poisson correction (the inertial Schur "
          "complement, solved by IC(0)-CG), so a deep fluid builds its hydrostatic pressure in a few "
          "updates; a quasi-static soil test needs none and builds none.",
      .params = {
          real("penalty", u::kDimensionless, 10.0, between(0.1, 1e4),
               "augmented-Lagrangian penalty kappa in units of the particle's stiffness "
               "eta + rho l0^2/dt; larger converges in fewer pressure updates, each velocity solve harder"),
          real("stabilization", u::kDimensionless, 0.5, between(0.0, 10.0),
               "weight c_s of the term that suppresses zero-energy (hourglass) velocity modes; "
               "it vanishes for linear velocity fields"),
          real("tolerance", u::kDimensionless, 1e-5, Range{.min = 0.0, .max = 0.1, .min_inclusive = false},
               "relative residual of each velocity solve (block-Jacobi CG), relative to the whole load"),
          integer("max_iterations", 5000, between(1, 10000000), "CG iterations per velocity solve"),
          real("divergence_tolerance", u::kDimensionless, 1e-3,
               Range{.min = 0.0, .max = 1.0, .min_inclusive = false},
               "the pressure iteration stops when rms(div u) falls below this times the rms shear rate"),
          integer("max_pressure_iterations", 400, between(1, 10000),
                  "pressure (Uzawa) updates per step; reaching it without meeting "
                  "divergence_tolerance is a failed solve. A viscous body that starts at rest needs the "
                  "most: the soil bed of examples/jet_into_soil_2d.toml 193 at its first step (then 1 to 3), "
                  "with about as many CG iterations in all as 20 updates at penalty 100"),
          boolean("inertial_pressure", true,
                  "add the pressure-Poisson correction (inertial Schur complement) to each pressure "
                  "update where inertia is not negligible; false: the penalty alone, as before "
                  "(a deep fluid from rest then needs hundreds of updates)"),
          real("shifting", u::kDimensionless, 0.05, between(0.0, 1.0),
               "where inertia is not negligible: particle shifting at the start of each step, D / l0^2 "
               "(as the classic scheme's [shifting] coefficient; at most 0.05 l0 a step); 0: off. A "
               "particle whose inertia is negligible (a soil at rest) does not shift"),
          real("density_relaxation", u::kDimensionless, 0.05, between(0.0, 1.0),
               "where inertia is not negligible: the divergence constraint becomes "
               "div u = gamma (n - n0) / (n0 dt) at interior particles, which returns a packing that "
               "drifted from n0 in about 1/gamma steps; 0: div u = 0"),
      }};
  return s;
}

ConsistentSettings read_consistent_settings(const ParamValues& v) {
  ConsistentSettings c;
  c.penalty = v.real("penalty");
  c.stabilization = v.real("stabilization");
  c.tolerance = v.real("tolerance");
  c.max_iterations = static_cast<int>(v.integer("max_iterations"));
  c.divergence_tolerance = v.real("divergence_tolerance");
  c.max_pressure_iterations = static_cast<int>(v.integer("max_pressure_iterations"));
  c.inertial_pressure = v.boolean("inertial_pressure");
  c.shifting = v.real("shifting");
  c.density_relaxation = v.real("density_relaxation");
  return c;
}

}  // namespace mpsoil
