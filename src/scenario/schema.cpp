#include "scenario/schema.hpp"

#include <array>
#include <map>
#include <stdexcept>

#include "models/material_model.hpp"
#include "scenario/material_library.hpp"
#include "solver/scheme.hpp"
#include "solver/surface_tension_settings.hpp"

namespace mpsoil::scenario_schema {

using namespace params;
namespace u = units;
using units::Dimension;

const Schema& simulation() {
  static const Schema s{
      .name = "simulation",
      .doc = "What is simulated: dimension, particle size, duration, body force.",
      .params = {
          integer("dimension", std::nullopt, between(2, 3), "spatial dimension: 2 (plane) or 3"),
          real("particle_spacing", u::kLength, std::nullopt, greater_than(0.0),
               "initial particle spacing l0: the lattice on which every body is filled"),
          real("end_time", u::kTime, std::nullopt, greater_than(0.0), "simulated time at which the run ends"),
          [] {
            auto p = vector("gravity", u::kAcceleration, std::nullopt,
                            "body force per unit mass, one component per axis");
            p.default_note = "9.81 m/s^2 downwards along the last axis (-y in 2-D, -z in 3-D)";
            return p;
          }(),
          integer("threads", 0, at_least(0), "OpenMP threads for this run; 0 uses every core"),
      }};
  return s;
}

const Schema& mps() {
  static const Schema s{
      .name = "mps",
      .doc =
          "MPS discretisation (docs/theory.md §3): influence radii as multiples of the particle spacing l0.",
      .params = {
          real("radius_number_density", u::kDimensionless, 2.1, between(2.0, 5.0),
               "influence radius of the number density and the gradient, in units of l0"),
          [] {
            auto p = real("radius_laplacian", u::kDimensionless, 3.1, between(2.0, 5.0),
                          "influence radius of the Laplacian (viscosity, pressure Poisson), in units of l0");
            p.value_2d = Value{4.0};
            return p;
          }(),
      }};
  return s;
}

const Schema& output() {
  static const Schema s{
      .name = "output",
      .doc = "What is written to the output folder.",
      .params = {
          [] {
            auto p = real("frame_interval", u::kTime, std::nullopt, greater_than(0.0),
                          "simulated time between two particle frames (VTU)");
            p.default_note = "end_time / 50";
            return p;
          }(),
          choice(
              "precision", "float32", {"float32", "float64"},
              "floating-point type of the positions and the point data in the frames: float32 (7 significant "
              "digits, half the size) or float64 (the values as computed, bit for bit, as the study scripts "
              "that read frames back ask for); the time and the integer arrays are exact in both"),
          choice("compression", "zlib", {"zlib", "none"},
                 "compression of the frames: zlib (VTK's vtkZLibDataCompressor, read by ParaView and any VTK "
                 "reader) or none (raw binary, which simple readers can map directly)"),
          integer("compression_level", 1, between(1, 9),
                  "zlib level: 1 fastest, 9 smallest (docs/PERFORMANCE.md measures 1 against 6)"),
      }};
  return s;
}

const Schema& domain() {
  static const Schema s{
      .name = "domain",
      .doc = "The region particles may occupy. A fluid particle that leaves it stops the run, except across "
             "a periodic axis, where it re-enters on the other side.",
      .params = {
          [] {
            auto p = vector("min", u::kLength, std::nullopt, "lower corner");
            p.default_note = "bounding box of all bodies, grown by its own size on every side";
            return p;
          }(),
          [] {
            auto p = vector("max", u::kLength, std::nullopt, "upper corner");
            p.default_note = "see min";
            return p;
          }(),
          choice_list("periodic", {}, {"x", "y", "z"},
                      "axes along which the domain wraps (min and max must then be given)"),
      }};
  return s;
}

const Schema& time_step() {
  static const Schema s{
      .name = "time_step",
      .doc = "Adaptive step size: the smallest of the Courant limit C l0 / |u|max, the acceleration limit "
             "C sqrt(l0 / |a|max) (|a| measured over the last step, |g| at the start), the explicit-viscosity "
             "limit when viscosity is explicit, and dt_max.",
      .params = {
          real("courant", u::kDimensionless, 0.2, Range{.min = 0.0, .max = 1.0, .min_inclusive = false},
               "Courant number C"),
          [] {
            auto p = real("dt_max", u::kTime, std::nullopt, greater_than(0.0), "largest step");
            p.default_note = "output.frame_interval";
            return p;
          }(),
          real("dt_min", u::kTime, 1e-10, greater_than(0.0),
               "smallest step; a step driven below it stops the run with a numerical fault"),
          [] {
            auto p = real("dt_initial", u::kTime, std::nullopt, greater_than(0.0), "first step");
            p.default_note = "the adaptive limit";
            return p;
          }(),
      }};
  return s;
}

const Schema& solver() {
  static const Schema s{
      .name = "solver",
      .doc =
          "Which formulation advances the flow (docs/theory.md §4). Each scheme has its own sections: "
          "classic "
          "[pressure], [viscosity], [collision] and [shifting]; consistent [consistent]. Every section is "
          "read and checked whichever scheme is chosen, so one key switches a file between them.",
      .params = {
          [] {
            std::string doc;
            for (const auto& info : solver_schemes())
              doc += (doc.empty() ? "" : "; ") + info.name + ": " + info.doc;
            return choice("scheme", "classic", solver_scheme_names(), doc);
          }(),
      }};
  return s;
}

namespace {
std::vector<std::string> model_names() {
  std::vector<std::string> v;
  for (const auto& m : material_models()) v.push_back(m.name);
  return v;
}
}  // namespace

std::vector<std::string> material_preset_names() {
  std::vector<std::string> v;
  for (const LibraryMaterial& m : material_library()) v.push_back(m.name);
  return v;
}

const Schema& material_common() {
  static const Schema s{
      .name = "materials.<name>",
      .doc = "A material, referenced by name from bodies. The model's own keys follow the common ones.",
      .params = {
          [] {
            auto p =
                choice("preset", std::nullopt, material_preset_names(),
                       "start from a material of the library (materials/*.toml, listed below); keys given in "
                       "the table override it");
            p.default_note = "none";
            return p;
          }(),
          with_default_note(
              text("from", std::nullopt,
                   "a material file to start from ([material], as `mpsoil calibrate` writes it: "
                   "material.toml), relative to the scenario file; keys given in the table override it"),
              "none"),
          choice("model", "newtonian", model_names(), "constitutive model, see the model sections below"),
          [] {
            // Calibrations search it over the soils of practice; it barely
            // changes a strength (paper Table 2), so it has no law.
            auto p =
                with_search(real("density", u::kDensity, std::nullopt, kDensityRange, "mass density rho"),
                            {.lower = 500.0,
                             .upper = 2500.0,
                             .unit = "kg/m³",
                             .identified_by = "weighing the specimen (it is measured, not fitted)"});
            p.default_note = "required unless a preset gives it";
            return p;
          }(),
          real("surface_tension", u::kSurfaceTension, 0.0, at_least(0.0),
               "surface tension coefficient sigma"),
      }};
  return s;
}

const Schema& material(std::string_view model) {
  static const std::map<std::string, Schema, std::less<>> merged = [] {
    std::map<std::string, Schema, std::less<>> m;
    for (const auto& info : material_models()) {
      Schema s = material_common();
      s.name = "materials.<name> (model " + info.name + ")";
      for (const auto& p : info.schema().params) s.params.push_back(p);
      m.emplace(info.name, std::move(s));
    }
    return m;
  }();
  return merged.find(model)->second;
}

const std::vector<const Schema*>& section_schemas() {
  // The loop's sections, then the scheme selector followed by every
  // scheme's own, then the physics both schemes share.
  static const std::vector<const Schema*> v = [] {
    std::vector<const Schema*> all = {&simulation(), &mps(), &time_step(), &solver()};
    for (const auto& info : solver_schemes())
      for (const Schema* section : info.sections()) all.push_back(section);
    for (const Schema* shared : {&surface_tension_schema(), &domain(), &output()}) all.push_back(shared);
    return all;
  }();
  return v;
}

const std::vector<std::string>& shape_names() {
  static const std::vector<std::string> v = {"box", "cylinder", "sphere", "mesh"};
  return v;
}

const std::vector<std::string>& top_level_sections() {
  static const std::vector<std::string> v = [] {
    std::vector<std::string> names;
    for (const Schema* section : section_schemas()) names.push_back(section->name);
    for (const char* table : {"materials", "bodies", "inlets", "outlets", "probes"}) names.push_back(table);
    return names;
  }();
  return v;
}

const Schema& body_common() {
  static const Schema s{
      .name = "bodies",
      .doc = "An array of tables ([[bodies]]): each a shape filled with particles (a fluid or soil body) or "
             "made a rigid wall of wall and dummy particles.",
      .params = {
          text("name", std::nullopt, "unique name of the body (used in messages, output and --set)"),
          choice("role", std::nullopt, {"fluid", "fixed_wall", "moving_wall"},
                 "fluid: filled with moving particles; fixed_wall / moving_wall: rigid boundary"),
          text("material", std::nullopt, "name of a [materials.<name>] table"),
          choice("shape", std::nullopt, shape_names(), "geometry of the body; its keys are listed below"),
          choice("wall", "solid", {"solid", "container"},
                 "walls only: 'solid' puts the layers inside the shape; 'container' builds a tank outside "
                 "a box (the box is the tank's inside)"),
          choice_list("open_faces", {}, {"-x", "+x", "-y", "+y", "-z", "+z"},
                      "container walls only: faces of the box left open (e.g. [\"+z\"] for an open top)"),
          integer("wall_layers", 2, between(1, 5), "walls only: layers that take part in the pressure solve"),
          [] {
            auto p = integer("dummy_layers", std::nullopt, between(0, 8),
                             "walls only: further layers that only complete the number density");
            p.default_note = "enough for the largest radius: floor(radius) - wall_layers";
            return p;
          }(),
          choice("slip", "no_slip", {"no_slip", "free_slip"},
                 "walls only: no_slip (the fluid sticks to the wall) or free_slip (no tangential stress)"),
          [] {
            auto p = vector("velocity", u::kVelocity, std::nullopt,
                            "fluid: initial velocity; moving_wall: prescribed constant velocity");
            p.default_note = "zero";
            return p;
          }(),
          time_table("motion", u::kVelocity,
                     "moving_wall only, instead of velocity: the prescribed velocity as a table of rows [t, v_x, "
                     "v_y(, v_z)], e.g. [[0, 0, 0], [\"2 s\", \"1 mm/s\", 0]]; linear between rows, the first row's "
                     "velocity before it and the last row's after it"),
      }};
  return s;
}

const Schema& inlet() {
  static const Schema s{
      .name = "inlets",
      .doc =
          "An array of tables ([[inlets]]): a velocity inlet (a nozzle) that emits fluid particles of a "
          "material across its exit, a line segment (2-D) or a disc (3-D) of the given diameter, at the "
          "given speed along its direction. The particles come in layers on a lattice of spacing l0 across "
          "the exit; a layer appears at the exit each time the emitted length (the integral of the speed "
          "over time) has grown by l0, so the mass flow is rho U (particles per layer) l0^(d-1). Emitted "
          "particles are held at the inlet velocity until they are buffer_length downstream of the exit, "
          "so that the pressure of the flow in front cannot push them back into the nozzle. Both "
          "schemes: the classic one solves their pressure with the fluid's; the consistent one takes "
          "their velocity as given, as a moving wall's, and the free fluid's rows carry the constraint.",
      .params = {
          text("name", std::nullopt,
               "unique name of the inlet (log.csv columns, messages, --set inlets.<name>.<key>)"),
          text("material", std::nullopt, "name of a [materials.<name>] table: what the inlet emits"),
          vector("center", u::kLength, std::nullopt, "centre of the nozzle exit; must lie inside the domain"),
          vector("direction", u::kDimensionless, std::nullopt,
                 "direction of the flow out of the nozzle (normalised when loaded; must not be zero)"),
          real("diameter", u::kLength, std::nullopt, greater_than(0.0),
               "width of the exit (2-D) or diameter of its disc (3-D); at least particle_spacing. The "
               "exit holds round(diameter / l0) lattice points across (in 3-D those of a square lattice "
               "that lie within the disc)"),
          [] {
            auto p =
                real("speed", u::kVelocity, std::nullopt, greater_than(0.0), "speed of the emitted fluid U");
            p.default_note = "required unless speed_table is given";
            return p;
          }(),
          scalar_time_table("speed_table", u::kVelocity, at_least(0.0),
                            "instead of speed: the speed in time as rows [t, U], e.g. [[0, 0], [\"0.1 s\", "
                            "\"1 m/s\"]]; linear between rows, the first row's speed before it and the last "
                            "row's after it; the emitted length is its exact integral"),
          real("start_time", u::kTime, 0.0, at_least(0.0), "time at which the inlet opens"),
          [] {
            auto p = real("end_time", u::kTime, std::nullopt, greater_than(0.0),
                          "time at which the inlet closes; after it the held particles are released");
            p.default_note = "open until the run ends";
            return p;
          }(),
          [] {
            auto p = real("buffer_length", u::kDimensionless, std::nullopt, between(1.0, 20.0),
                          "distance downstream of the exit, in units of l0, over which emitted particles "
                          "are held at the inlet velocity");
            p.default_note =
                "the largest influence radius (4 l0 in 2-D, 3.1 l0 in 3-D with the [mps] defaults): "
                "the first free particle then has a full neighbourhood of held ones behind it";
            return p;
          }(),
      }};
  return s;
}

const Schema& outlet() {
  static const Schema s{
      .name = "outlets",
      .doc =
          "An array of tables ([[outlets]]): a sink. At the end of every step the fluid particles "
          "inside the box are removed (wall and dummy particles are never removed). The box must "
          "overlap the domain. Both schemes.",
      .params = {
          text("name", std::nullopt, "unique name of the outlet (log.csv columns, messages)"),
          vector("min", u::kLength, std::nullopt, "lower corner of the box"),
          vector("max", u::kLength, std::nullopt, "upper corner of the box"),
      }};
  return s;
}

const std::vector<std::string>& probe_fields() {
  static const std::vector<std::string> v = {"pressure", "velocity", "number_density", "shear_rate",
                                             "viscosity"};
  return v;
}

const Schema& probe() {
  static const Schema s{
      .name = "probes",
      .doc =
          "An array of tables ([[probes]]): a measurement written every step of `mpsoil run` to "
          "probes/<name>.csv (a header with units) and plotted to probes/<name>.svg when the run ends. "
          "point: particle fields at a point, interpolated with the MPS kernel (w = r_e/r - 1, r_e the "
          "number-density radius, normalised by the sum of weights; nan where no fluid particle is within "
          "r_e); line: the same at `points` points from position to end; surface_height: the top of the "
          "fluid above a position (the highest fluid particle within l0 of the vertical line through it, "
          "plus l0/2); body_force: the pressure and viscous force on a wall body; flux: the mass and "
          "volume flow of fluid through the plane through position with the given normal, "
          "sum of m u.n / l0 over the particles within l0/2 of it (positive along the normal).",
      .params = {
          text("name", std::nullopt, "unique name of the probe (its CSV and plot file)"),
          choice("type", std::nullopt, {"point", "line", "surface_height", "body_force", "flux"},
                 "what the probe measures (see above)"),
          with_default_note(vector("position", u::kLength, std::nullopt,
                                   "the point (point), the line's start (line), the vertical line's "
                                   "position (surface_height; its vertical coordinate is not used), a "
                                   "point of the plane (flux)"),
                            "required except for body_force"),
          with_default_note(vector("end", u::kLength, std::nullopt, "the line's end (line)"),
                            "required for line"),
          integer("points", 11, between(2, 1000), "sample points along the line, ends included (line)"),
          choice_list("fields", {"pressure", "velocity"}, probe_fields(),
                      "the particle fields of a point or line probe: pressure [Pa], velocity [m/s] (its "
                      "components), number_density [-], shear_rate [1/s], viscosity [Pa s]"),
          with_default_note(text("body", std::nullopt, "name of a wall body (body_force)"),
                            "required for body_force"),
          with_default_note(vector("normal", u::kDimensionless, std::nullopt,
                                   "normal of the plane (flux; normalised when loaded)"),
                            "required for flux"),
      }};
  return s;
}

const Schema& shape_keys(std::string_view shape) {
  static const Schema box{
      .name = "box",
      .doc = "Axis-aligned box.",
      .params = {vector("min", u::kLength, std::nullopt, "lower corner"),
                 vector("max", u::kLength, std::nullopt, "upper corner")}};
  static const Schema cylinder{
      .name = "cylinder",
      .doc = "Circular cylinder. In 2-D a cylinder whose axis lies in the plane is its axial section "
             "(a rectangle 2*radius wide), so the same scenario gives the plane-strain counterpart.",
      .params = {vector("center", u::kLength, std::nullopt, "centre of the base (the end with the lower axial coordinate)"),
                 real("radius", u::kLength, std::nullopt, greater_than(0.0), "radius"),
                 real("height", u::kLength, std::nullopt, greater_than(0.0), "length along the axis"),
                 [] {
                   auto p = choice("axis", "z", {"x", "y", "z"}, "axis direction");
                   p.value_2d = Value{std::string("y")};
                   return p;
                 }()}};
  static const Schema sphere{.name = "sphere",
                             .doc = "Sphere (a disk in 2-D).",
                             .params = {vector("center", u::kLength, std::nullopt, "centre"),
                                        real("radius", u::kLength, std::nullopt, greater_than(0.0), "radius")}};
  static const Schema mesh{
      .name = "mesh",
      .doc = "A closed triangle mesh from CAD (STL, ASCII or binary, told apart by content; 3-D only). It is "
             "checked before any particle is made (closed, consistently oriented, no degenerate or non-finite "
             "triangles; a mesh that faces inward is reversed) and placed by p = translation + R (unit scale "
             "p_file). A fluid body fills its inside; a solid wall gets its layers inside its surface.",
      .params = {text("file", std::nullopt, "STL file, relative to the folder of the scenario file"),
                 text("unit", std::nullopt,
                      "length unit of the file's coordinates, e.g. \"mm\" (STL files carry no unit)"),
                 real("scale", u::kDimensionless, 1.0, greater_than(0.0), "uniform scale factor"),
                 vector("rotation", u::kDimensionless, std::vector<double>{0.0, 0.0, 0.0},
                        "angles in degrees about the fixed x, then y, then z axis through the file's origin"),
                 vector("translation", u::kLength, std::vector<double>{0.0, 0.0, 0.0}, "shift, applied last"),
                 boolean("allow_open_mesh", false,
                         "build the body even if the mesh has holes or non-manifold edges: a point is then inside "
                         "where at least half of six axis rays (+-x, +-y, +-z) see it inside")}};
  if (shape == "box") return box;
  if (shape == "mesh") return mesh;
  if (shape == "cylinder") return cylinder;
  if (shape == "sphere") return sphere;
  throw std::logic_error("unknown shape");
}

const Schema& body(std::string_view shape) {
  static const std::map<std::string, Schema, std::less<>> merged = [] {
    std::map<std::string, Schema, std::less<>> m;
    for (const auto& name : shape_names()) {
      Schema s = body_common();
      s.name = "bodies (shape " + name + ")";
      for (const auto& p : shape_keys(name).params) s.params.push_back(p);
      m.emplace(name, std::move(s));
    }
    return m;
  }();
  return merged.find(shape)->second;
}

}  // namespace mpsoil::scenario_schema
