#include "scenario/schema.hpp"

#include <array>
#include <map>
#include <stdexcept>

#include "models/material_model.hpp"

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
      .doc = "MPS discretisation (SPEC §3): influence radii as multiples of the particle spacing l0.",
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

const Schema& pressure() {
  static const Schema s{
      .name = "pressure",
      .doc = "Pressure Poisson equation (semi-implicit MPS, SPEC §3).",
      .params = {
          choice("source", "density", {"density", "mixed"},
                 "density: relaxation (rho/dt_s^2)(n* - n0)/n0 (Koshizuka & Oka 1996; dt_s: see "
                 "density_step_factor); mixed: velocity divergence plus a weighted density term (Tanaka & "
                 "Masunaga 2010)"),
          real("relaxation", u::kDimensionless, 0.2, Range{.min = 0.0, .max = 1.0, .min_inclusive = false},
               "density source only: relaxation coefficient that scales the source (0.2 in the reference MPS "
               "code of Koshizuka's group; 1 is the unrelaxed source of Koshizuka & Oka 1996)"),
          real("mixed_weight", u::kDimensionless, 0.05, between(0.0, 1.0),
               "mixed source only: weight gamma of the density term"),
          real(
              "density_step_factor", u::kDimensionless, 0.1, between(0.0, 1.0),
              "the density term's stiffness is rho/dt_s^2 (both sources), with dt_s the step that the "
              "Courant and acceleration limits of [time_step] allow (dt_max, the viscous and capillary "
              "limits and the landing on frame times left out), no shorter than dt and no longer than (a) "
              "this factor times sqrt(l0 / a_p), a_p the largest acceleration the pressure gave a fluid "
              "particle in the last step (|g| before the first), (b) the viscous time rho l0^2 / (2 d eta) "
              "of the least viscous fluid particle, (c) density_step_ratio dt. So a step forced below those "
              "limits corrects the density error at the same rate in time, not the same share per step. 0 is "
              "the classic form, dt_s = dt, where the same particle disorder kicks harder the shorter the "
              "step: a dam break at l0 = H/20 with dt_max 0.125 ms then holds, before the impact, twice to "
              "seven times the kinetic energy that the fall released (docs/VERIFICATION.md, "
              "dam_break_lobovsky_2d_study). (a) keeps a fluid at rest, whose Courant limit grows without "
              "bound, stiff enough to carry its weight: with dt_s capped at 3 dt instead, the 3-D "
              "hydrostatic column at dt = 2 ms lost particles through its floor. (b): past the viscous time "
              "viscosity damps the kicks anyway, and a longer dt_s only lets the density error pile up (the "
              "quasi-static UCT of the classic scheme, whose steps are far beyond it, keeps the classic "
              "form). The density source removes the share relaxation of the velocity divergence in every "
              "step whatever dt_s"),
          real("density_step_ratio", u::kDimensionless, 8.0, at_least(1.0),
               "the largest dt_s / dt (see density_step_factor; 1 is the classic form): the density error "
               "piles up over the steps of one dt_s. Without this cap the dam break at l0 = H/20 with dt_max "
               "0.0625 ms ran early in the collapse at dt_s = 38 dt and shot a particle out of the domain"),
          real("compressibility", Dimension{1, -1, 2}, 0.45e-9, at_least(0.0),
               "artificial compressibility alpha [1/Pa] added to the diagonal as alpha rho/dt^2 (Ikeda et "
               "al. 2001)"),
          choice("surface_detection", "asymmetry", {"number_density", "neighbor_count", "asymmetry"},
                 "number_density: surface if n < beta n0; neighbor_count: surface if n < beta n0 or the "
                 "neighbour count is below neighbor_threshold times the lattice count; asymmetry: surface if "
                 "n < beta n0 and either |sum_j w_ij x_ij| / (n0 l0) > asymmetry_threshold (a one-sided "
                 "neighbourhood) or n < sparse_threshold n0 (after Khayyer, Gotoh & Shao 2009)"),
          real("surface_threshold", u::kDimensionless, 0.97, between(0.5, 1.0),
               "beta of the number-density test"),
          real("neighbor_threshold", u::kDimensionless, 0.85, between(0.5, 1.0),
               "of the neighbour-count test"),
          real("asymmetry_threshold", u::kDimensionless, 0.2, between(0.0, 1.0),
               "of the asymmetry test; on the lattice a particle of the top row has 0.33 (R = 2.1 l0), one "
               "row below 0.015"),
          real("sparse_threshold", u::kDimensionless, 0.8, between(0.0, 1.0),
               "of the asymmetry test: below this n/n0 a particle is surface whatever its neighbourhood"),
          choice("gradient", "corrected", {"p_hat", "corrected"},
                 "pressure gradient against p_hat = min over the neighbours: p_hat is paper Eq. 5 "
                 "(Koshizuka & Oka 1996); corrected multiplies it by the corrective matrix (Khayyer & Gotoh "
                 "2011), exact for a linear pressure on any particle arrangement"),
          [] {
            auto p = real("correction_threshold", u::kDimensionless, 0.8, between(0.05, 1.0),
                          "corrected gradient only: the corrective matrix is used where its determinant is at "
                          "least this fraction of the lattice value (1/d)^d, elsewhere (at and next to the free "
                          "surface) the p_hat form; on the lattice the top row has 0.43 (2-D) and 0.35 (3-D). "
                          "In 3-D, 0.5 left the hydrostatic column's pressure about 1 cm low at every l0 and "
                          "threw particles out of the 3-D dam-break tank (docs/VERIFICATION.md, hydrostatic_3d)");
            p.value_2d = Value{0.5};
            return p;
          }(),
          boolean("clamp_negative", true, "set negative pressures to zero after the solve"),
          real("tolerance", u::kDimensionless, 1e-8, Range{.min = 0.0, .max = 0.1, .min_inclusive = false},
               "relative residual of the pressure solve"),
          integer("max_iterations", 2000, between(1, 1000000), "iteration limit of the pressure solve"),
          choice("preconditioner", "auto", {"auto", "none", "jacobi", "ssor", "ic0", "amg"},
                 "preconditioner of the CG solve; auto: jacobi below 10000 unknowns, amg (smoothed "
                 "aggregation) above"),
          integer(
              "preconditioner_reuse", 20, between(0, 1000),
              "steps in a row that may carry the last AMG hierarchy over to the new pressure matrix (its "
              "aggregates follow the particles) before a fresh set-up, sooner when the iterations grew by "
              "half; 0: a fresh set-up every step. Carrying it over halved the 2-D dam-break benchmark's "
              "pressure solve; 20 against 10 saves another 3 % of it (5 % in 3-D), 30 is slower again "
              "(docs/PERFORMANCE.md). A checkpoint holds no hierarchy, so checkpoints and stop "
              "requests wait for the next step whose solve sets up afresh (at most this many steps): a "
              "resumed run is then bitwise the uninterrupted one"),
          choice("on_failure", "stop", {"stop", "continue"},
                 "what a solve that does not converge does: stop the run (final frame written) or continue"),
      }};
  return s;
}

const Schema& viscosity() {
  static const Schema s{
      .name = "viscosity",
      .doc = "Viscous term of the predictor.",
      .params = {
          choice("method", "auto", {"auto", "explicit", "implicit"},
                 "auto: implicit (backward Euler) whenever the explicit limit rho l0^2/(2 d eta) would force a "
                 "smaller step than the other limits, else explicit"),
          choice("no_slip_wall", "mirror", {"mirror", "wall_velocity"},
                 "how no-slip walls hold the fluid. mirror: wall and dummy particles take the fluid particle's "
                 "velocity mirrored through the wall surface (Morris et al. 1997), so no-slip holds on the surface "
                 "half a spacing outside the last fluid row (channel-flow error second order in l0); "
                 "wall_velocity: they carry the wall's own velocity (classic MPS), which moves the no-slip plane "
                 "about 0.85 l0 into the wall (first order in l0, see docs/VERIFICATION.md)"),
          real("tolerance", u::kDimensionless, 1e-8, Range{.min = 0.0, .max = 0.1, .min_inclusive = false},
               "relative residual of the implicit viscosity solve"),
          integer("max_iterations", 2000, between(1, 1000000), "iteration limit of the viscosity solve"),
          choice("preconditioner", "auto", {"auto", "none", "jacobi", "ssor", "ic0", "amg"},
                 "preconditioner of the CG solve; auto: jacobi below 20000 unknowns, amg (smoothed "
                 "aggregation) above"),
      }};
  return s;
}

const Schema& collision() {
  static const Schema s{
      .name = "collision",
      .doc = "Collision term against particle clumping (Lee et al. 2011): pairs closer than distance x l0 "
             "that approach each other exchange momentum.",
      .params = {
          boolean("enabled", true, "apply the collision term"),
          real("distance", u::kDimensionless, 0.5, between(0.1, 1.0), "collision distance, in units of l0"),
          real("restitution", u::kDimensionless, 0.2, between(0.0, 1.0), "coefficient of restitution"),
      }};
  return s;
}

const Schema& solver() {
  static const Schema s{
      .name = "solver",
      .doc = "Which formulation advances the flow (SPEC §4), and the settings of the consistent one.",
      .params = {
          choice("scheme", "classic", {"classic", "consistent"},
                 "classic: semi-implicit MPS as in Koshizuka & Oka (1996) and the paper's MPS-CAE (pressure "
                 "Poisson equation, Laplacian viscosity, p = 0 at the free surface); consistent: one implicit, "
                 "coupled velocity-pressure solve per step in the energy form, with the full viscous stress "
                 "2 eta D, a traction-free surface and wall forces as exact reactions (needed for viscous "
                 "soil, see docs/VERIFICATION.md)"),
          real("penalty", u::kDimensionless, 10.0, between(0.1, 1e4),
               "consistent: augmented-Lagrangian penalty kappa in units of the particle's stiffness "
               "eta + rho l0^2/dt; larger converges in fewer pressure updates, each velocity solve harder"),
          real("stabilization", u::kDimensionless, 0.5, between(0.0, 10.0),
               "consistent: weight c_s of the term that suppresses zero-energy (hourglass) velocity modes; "
               "it vanishes for linear velocity fields"),
          real("tolerance", u::kDimensionless, 1e-5, Range{.min = 0.0, .max = 0.1, .min_inclusive = false},
               "consistent: relative residual of each velocity solve (block-Jacobi CG), relative to the whole load"),
          integer("max_iterations", 5000, between(1, 10000000), "consistent: CG iterations per velocity solve"),
          real("divergence_tolerance", u::kDimensionless, 1e-3, Range{.min = 0.0, .max = 1.0, .min_inclusive = false},
               "consistent: the pressure iteration stops when rms(div u) falls below this times the rms shear rate"),
          integer("max_pressure_iterations", 40, between(1, 10000),
                  "consistent: pressure (Uzawa) updates per step; reaching it without meeting "
                  "divergence_tolerance is a failed solve"),
      }};
  return s;
}

const Schema& shifting() {
  static const Schema s{
      .name = "shifting",
      .doc = "Particle shifting (after Xu et al. 2009, Lind et al. 2012): after the correction each interior "
             "fluid particle moves by -coefficient l0^2 (d/n0) sum_j x_ij w_ij / r_ij^2, away from the crowded "
             "side of its neighbourhood, at most max_shift; next to the free surface only along it.",
      .params = {
          boolean("enabled", true, "apply particle shifting"),
          real("coefficient", u::kDimensionless, 0.05, between(0.0, 1.0), "D / l0^2 of the shift per step"),
          real("max_shift", u::kDimensionless, 0.05, between(0.0, 1.0), "largest shift per step, in units of l0"),
      }};
  return s;
}

const Schema& surface_tension() {
  static const Schema s{
      .name = "surface_tension",
      .doc = "Surface tension of the free surface (paper Eq. 2, the continuum-surface-force term sigma kappa "
             "delta n; solver/surface_tension.hpp): each fluid particle near the surface feels sigma kappa grad C / "
             "S, with C the smoothed fluid fraction, kappa the divergence of its outward normal and S the lattice "
             "integral of |grad C| across a flat surface. sigma is the particle's material's surface_tension. "
             "Interfaces between two fluids carry no tension.",
      .params = {
          boolean("enabled", false,
                  "apply surface tension to the materials with surface_tension > 0 (off by default: the presets "
                  "carry the paper's sigma, and for soil the paper found it negligible)"),
          real("time_step_factor", u::kDimensionless, 1.0, between(0.01, 1.0),
               "the step stays below this times the capillary limit of Galusinski & Vigneaux (2008), "
               "(C2 tau_mu + sqrt((C2 tau_mu)^2 + 4 C1 tau_rho^2))/2 with tau_mu = eta l0/sigma, tau_rho = "
               "sqrt(rho l0^3/sigma), C1 = 0.01, C2 = 10 (viscosity damps the shortest capillary waves: a soil "
               "is not limited)"),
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
  for (const auto& p : material_presets()) v.push_back(p.name);
  return v;
}

const Schema& material_common() {
  static const Schema s{
      .name = "materials.<name>",
      .doc = "A material, referenced by name from bodies. The model's own keys follow the common ones.",
      .params = {
          [] {
            auto p = choice("preset", std::nullopt, material_preset_names(),
                            "start from a built-in material; keys given in the table override it");
            p.default_note = "none";
            return p;
          }(),
          choice("model", "newtonian", model_names(), "constitutive model, see the model sections below"),
          [] {
            auto p = real("density", u::kDensity, std::nullopt, kDensityRange, "mass density rho");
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

std::span<const MaterialPreset> material_presets() {
  static const std::array presets = {
      MaterialPreset{"water", "water at 20 °C (paper Table 1; viscosity not given there)",
                     "model = \"newtonian\"\ndensity = 1000.0\nviscosity = 1.0e-3\nsurface_tension = 0.10\n"},
      MaterialPreset{"ground", "the paper's ground (Table 1): Bingham soil, tau_y 60 kPa, eta_p 17000 Pa*s, C_y 1e-4",
                     "model = \"bingham\"\ndensity = 1600.0\nyield_stress = 60000.0\nplastic_viscosity = 17000.0\n"
                     "yield_parameter = 1.0e-4\nsurface_tension = 0.002\n"},
  };
  return presets;
}

const std::vector<const Schema*>& section_schemas() {
  static const std::vector<const Schema*> v = {&simulation(), &mps(), &time_step(), &pressure(),
                                               &viscosity(),  &collision(), &solver(), &shifting(), &surface_tension(), &domain(), &output()};
  return v;
}

const std::vector<std::string>& shape_names() {
  static const std::vector<std::string> v = {"box", "cylinder", "sphere", "mesh"};
  return v;
}

const std::vector<std::string>& top_level_sections() {
  static const std::vector<std::string> v = {"simulation", "mps",    "time_step", "pressure",        "viscosity",
                                             "collision",  "solver", "shifting",  "surface_tension", "domain",
                                             "output",     "materials", "bodies", "inlets",          "outlets"};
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
          "so that the pressure of the flow in front cannot push them back into the nozzle. Classic "
          "scheme only.",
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
          "overlap the domain. Classic scheme only.",
      .params = {
          text("name", std::nullopt, "unique name of the outlet (log.csv columns, messages)"),
          vector("min", u::kLength, std::nullopt, "lower corner of the box"),
          vector("max", u::kLength, std::nullopt, "upper corner of the box"),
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
