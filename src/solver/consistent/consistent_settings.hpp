#pragma once
// The settings of the consistent scheme (solver/consistent/consistent_scheme.hpp),
// declared where they are used: the section [consistent].
#include "params/param_spec.hpp"
#include "params/param_values.hpp"

namespace mpsoil {

struct ConsistentSettings {
  double penalty{};               // kappa / (eta + rho l0^2/dt) of the Uzawa iteration
  double stabilization{};         // c_s of the hourglass term
  double tolerance{};             // relative residual of each velocity solve
  int max_iterations{};           // CG iterations per velocity solve
  double divergence_tolerance{};  // rms(div u) / rms(shear rate)
  int max_pressure_iterations{};  // Uzawa updates per step
  bool inertial_pressure{};       // the inertial Schur complement in each update (inertial_schur.hpp)
  // Where inertia matters (the same test): D / l0^2 of particle shifting
  // per step, and the relaxation gamma of the density-invariance source.
  double shifting{};
  double density_relaxation{};
};

const params::Schema& consistent_schema();
ConsistentSettings read_consistent_settings(const params::ParamValues& section);

}  // namespace mpsoil
