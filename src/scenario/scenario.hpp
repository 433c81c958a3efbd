#pragma once
// A scenario after loading: validated, in SI units, with every default
// resolved. Everything downstream (geometry, solver, output) reads this and
// never the TOML file.
#include <filesystem>
#include <array>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/vec.hpp"
#include "geometry/mesh_import.hpp"
#include "models/material_model.hpp"
#include "params/param_values.hpp"

namespace mpsoil {

struct MaterialSpec {
  std::string name;
  std::string model;       // registered model name, e.g. "newtonian"
  double density = 0.0;    // [kg/m^3]
  double surface_tension = 0.0;  // [N/m]
  params::ParamValues model_params;  // the model's own parameters
  std::shared_ptr<const MaterialModel> instance;
  SourceLocation where;
};

enum class ShapeKind { Box, Cylinder, Sphere, Mesh };
enum class BodyRole { Fluid, FixedWall, MovingWall };
enum class WallForm { Solid, Container };

const char* to_string(ShapeKind k);
const char* to_string(BodyRole r);

// One row of a body's velocity table: from `time` on the velocity moves
// linearly towards the next row's.
struct VelocityKnot {
  double time = 0.0;  // [s]
  Vec3 velocity{};    // [m/s]
};

struct BodySpec {
  std::string name;
  ShapeKind shape = ShapeKind::Box;
  BodyRole role = BodyRole::Fluid;
  std::size_t material = 0;  // index into Scenario::materials
  // Box: lower and upper corner.
  Vec3 min{}, max{};
  // Cylinder: centre of the base, axis (0 = x, 1 = y, 2 = z), radius, height.
  // Sphere: centre and radius.
  Vec3 center{};
  int axis = 2;
  double radius = 0.0;
  double height = 0.0;
  // Mesh: the STL file as given and resolved against the scenario file's
  // folder, its placement, and the mesh itself — read, checked and placed at
  // load, shared by copies of the scenario.
  std::string mesh_file_given;
  MeshTransform mesh_transform;
  std::shared_ptr<const ImportedMesh> mesh;
  // Walls: solid body, or a container around the box (walls outside it).
  WallForm wall_form = WallForm::Solid;
  unsigned open_faces = 0;  // container faces left open: bit 2*axis (-), 2*axis+1 (+)
  int wall_layers = 2;
  int dummy_layers = 2;
  bool free_slip = false;  // walls: no tangential stress on the fluid
  Vec3 velocity{};  // initial velocity (fluid) or prescribed constant velocity (moving wall)
  // Moving walls: a prescribed velocity in time instead of the constant one,
  // times strictly increasing (see simulation/body_motion.hpp). Empty: use `velocity`.
  std::vector<VelocityKnot> motion;
  SourceLocation where;
};

// A velocity inlet (nozzle): emits layers of fluid particles of `material`
// across a line segment (2-D) or a disc (3-D) of `diameter` centred on
// `center`, moving along `direction` at `speed` (simulation/inflow.hpp).
struct InletSpec {
  std::string name;
  std::size_t material = 0;  // index into Scenario::materials
  Vec3 center{};             // centre of the nozzle exit [m]
  Vec3 direction{};          // unit vector, downstream
  double diameter = 0.0;     // [m]
  double speed = 0.0;        // [m/s]; with a speed table: its largest value
  // The speed in time (rows t [s], U [m/s], linear between them); empty:
  // the constant `speed`.
  std::vector<std::array<double, 2>> speed_table;
  double start_time = 0.0;  // [s]
  double end_time = 0.0;    // [s]; infinity: until the run ends
  // Downstream distance over which emitted particles are held at the inlet velocity [m].
  double buffer_length = 0.0;
  SourceLocation where;
};

// A sink: fluid particles inside the box are removed at the end of every step.
struct OutletSpec {
  std::string name;
  Vec3 min{}, max{};  // [m]
  SourceLocation where;
};

// The solver settings below are filled, every field, by the loader
// (scenario/loader.cpp) from the sections of scenario/schema.cpp, which
// declare each default once, with its range and its documentation. So they
// carry no defaults of their own: a second copy here would drift (the
// values in SI units after loading, e.g. distances in m, not in l0).
struct TimeStepSettings {
  double courant{};
  double dt_max{};      // [s]
  double dt_min{};      // [s]
  double dt_initial{};  // [s]; 0: the adaptive limit
};

enum class PressureSource { Density, Mixed };
enum class SurfaceDetection { NumberDensity, NeighborCount, Asymmetry };
enum class GradientForm { PHat, Corrected };

struct PressureSettings {
  PressureSource source{};
  double relaxation{};
  double mixed_weight{};
  // Caps the density term's step at factor sqrt(l0 / a_p) (pressure.density_step_factor).
  double density_step_factor{};
  double density_step_ratio{};  // and at ratio dt (pressure.density_step_ratio)
  double compressibility{};  // [1/Pa]
  SurfaceDetection surface_detection{};
  double surface_threshold{};
  double neighbor_threshold{};
  double asymmetry_threshold{};  // of |sum w x| / (n0 l0)
  double sparse_threshold{};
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

// The two formulations of SPEC §4: `classic` is the standard semi-implicit
// MPS (projection with a pressure Poisson equation, Laplacian viscosity,
// p = 0 at the free surface); `consistent` is the coupled implicit
// velocity-pressure step of solver/stokes_step.hpp.
enum class Scheme { Classic, Consistent };

struct ConsistentSettings {
  double penalty{};               // kappa / (eta + rho l0^2/dt) of the Uzawa iteration
  double stabilization{};         // c_s of the hourglass term
  double tolerance{};             // relative residual of each velocity solve
  int max_iterations{};           // CG iterations per velocity solve
  double divergence_tolerance{};  // rms(div u) / rms(shear rate)
  int max_pressure_iterations{};  // Uzawa updates per step
};

// Particle shifting (solver/particle_shifting.hpp).
struct ShiftingSettings {
  bool enabled{};
  double coefficient{};  // D / l0^2 per step
  double max_shift{};    // absolute [m] (the schema's value is in l0)
};

// Surface tension (solver/surface_tension.hpp); sigma is per material.
struct SurfaceTensionSettings {
  bool enabled{};
  double time_step_factor{};  // of the capillary limit (solver/surface_tension.hpp)
};

struct DomainSettings {
  Vec3 min{}, max{};
  std::array<bool, 3> periodic{false, false, false};
};

struct Scenario {
  std::filesystem::path source_path;  // empty for a built-in scenario
  std::string source_text;            // the input, verbatim, for run.json
  std::string name;                   // scenario stem, used for default output folders

  int dimension = 3;
  double spacing = 0.0;               // l0 [m]
  double end_time = 0.0;              // [s]
  Vec3 gravity{};                     // [m/s^2]
  int threads = 0;                    // 0: all cores
  double radius_number_density = 0.0; // absolute [m] (number density and gradient)
  double radius_laplacian = 0.0;      // absolute [m]
  double frame_interval = 0.0;        // [s]
  TimeStepSettings time_step;
  PressureSettings pressure;
  ViscositySettings viscosity;
  CollisionSettings collision;
  Scheme scheme{};
  ConsistentSettings consistent;
  ShiftingSettings shifting;
  SurfaceTensionSettings surface_tension;
  DomainSettings domain;
  std::vector<MaterialSpec> materials;
  std::vector<BodySpec> bodies;
  std::vector<InletSpec> inlets;
  std::vector<OutletSpec> outlets;

  // Every section's resolved values (SI), by section name, for `check` and run.json.
  std::vector<std::pair<std::string, params::ParamValues>> sections;

  nlohmann::json resolved_json() const;
};

}  // namespace mpsoil
