#pragma once
// A scenario after loading: validated, in SI units, with every default
// resolved. Everything downstream (geometry, solver, output) reads this and
// never the TOML file.
#include <array>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/vec.hpp"
#include "geometry/body_spec.hpp"
#include "models/material_spec.hpp"
#include "neighbors/domain.hpp"
#include "params/param_values.hpp"
#include "solver/mps_constants.hpp"
#include "solver/surface_tension_settings.hpp"

namespace mpsoil {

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

// The settings of the time loop, filled, every field, by the loader
// (scenario/loader.cpp) from the sections of scenario/schema.cpp, which
// declare each default once, with its range and its documentation. So they
// carry no defaults of their own: a second copy here would drift (the
// values in SI units after loading, e.g. distances in m, not in l0). The
// schemes' own settings are not here: each scheme reads its sections from
// Scenario::sections (solver/scheme.hpp).
struct TimeStepSettings {
  double courant{};
  double dt_max{};      // [s]
  double dt_min{};      // [s]
  double dt_initial{};  // [s]; 0: the adaptive limit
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
  // The solver scheme, by its registered name (solver/scheme.hpp).
  std::string scheme;
  SurfaceTensionSettings surface_tension;
  DomainSettings domain;
  std::vector<MaterialSpec> materials;
  std::vector<BodySpec> bodies;
  std::vector<InletSpec> inlets;
  std::vector<OutletSpec> outlets;

  // What the loader found questionable but not wrong (a calibrated material
  // under another scheme): the commands say each on stderr.
  std::vector<std::string> warnings;

  // Every section's resolved values (SI), by section name: the schemes read
  // their settings from here, `check` and run.json list them.
  params::Sections sections;

  nlohmann::json resolved_json() const;
};

// The MPS constants of the scenario's lattice and radii.
MpsConstants make_mps_constants(const Scenario& sc);
// The domain as the neighbour search and the solver see it.
Domain domain_of(const Scenario& sc);

}  // namespace mpsoil
