#pragma once
// The settings of the classic scheme (solver/classic/classic_scheme.hpp),
// declared where they are used: the sections [pressure], [viscosity],
// [collision] and [shifting], and the values read from them (SI units: the
// distances given in l0 are in m here).
#include <string>
#include <vector>

#include "params/param_spec.hpp"
#include "params/param_values.hpp"
#include "solver/free_surface.hpp"
#include "solver/particle_shifting_settings.hpp"

namespace mpsoil {

enum class PressureSource { Density, Mixed };
enum class GradientForm { PHat, Corrected };

struct PressureSettings {
  PressureSource source{};
  double relaxation{};
  double mixed_weight{};
  // Caps the density term's step at factor sqrt(l0 / a_p) (pressure.density_step_factor).
  double density_step_factor{};
  double density_step_ratio{};  // and at ratio dt (pressure.density_step_ratio)
  double compressibility{};     // [1/Pa]
  FreeSurfaceSettings surface;  // the particles held at p = 0
  GradientForm gradient{};
  // Corrected gradient: smallest determinant of the corrective matrix,
  // relative to the lattice value, for which it is used (its default differs in 2-D and 3-D).
  double correction_threshold{};
  bool clamp_negative{};
  double tolerance{};
  int max_iterations{};
  std::string preconditioner;
  int preconditioner_reuse{};  // steps that may reuse the AMG hierarchy (0: none)
  bool continue_on_failure{};
};

enum class ViscosityMethod { Auto, Explicit, Implicit };
// How a no-slip wall enters the viscous term: its particles carry the
// fluid's velocity mirrored through the wall surface, or the wall's own.
enum class NoSlipWall { Mirror, WallVelocity };

struct ViscositySettings {
  ViscosityMethod method{};
  NoSlipWall wall{};
  double tolerance{};
  int max_iterations{};
  std::string preconditioner;
};

struct CollisionSettings {
  bool enabled{};
  double distance{};  // absolute [m]
  double restitution{};
};

struct ClassicSettings {
  PressureSettings pressure;
  ViscositySettings viscosity;
  CollisionSettings collision;
  ShiftingSettings shifting;
};

// The sections, in the order of the docs.
const params::Schema& pressure_schema();
const params::Schema& viscosity_schema();
const params::Schema& collision_schema();
const params::Schema& shifting_schema();
std::vector<const params::Schema*> classic_sections();

// From the parsed sections; spacing: l0 [m], for the keys given in l0.
ClassicSettings read_classic_settings(const params::Sections& sections, double spacing);

}  // namespace mpsoil
