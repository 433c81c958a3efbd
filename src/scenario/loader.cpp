#include "scenario/loader.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "core/input_file.hpp"
#include "core/printable.hpp"
#include "params/closest.hpp"
#include "params/toml_parse.hpp"
#include "scenario/inflow_loader.hpp"
#include "scenario/material_file.hpp"
#include "scenario/material_library.hpp"
#include "scenario/overrides.hpp"
#include "scenario/probe_loader.hpp"
#include "scenario/schema.hpp"
#include "solver/scheme.hpp"
#include "units/units.hpp"

namespace mpsoil {

namespace {

using params::ParamValues;
using params::ParseContext;

const toml::table* sub_table(const toml::table& root, std::string_view key, const std::string& file) {
  const toml::node* n = root.get(key);
  if (!n) return nullptr;
  if (!n->is_table())
    throw InputError(params::location_of(n->source()), fmt::format("'{}' must be a table ([{}])", key, key));
  (void)file;
  return n->as_table();
}

int read_dimension(const toml::table& sim) {
  const auto* spec = scenario_schema::simulation().find("dimension");
  const toml::node* n = sim.get("dimension");
  if (!n)
    throw InputError(params::location_of(sim.source()), "[simulation]: the required key 'dimension' is missing (2 or 3)");
  ParseContext ctx{.dimension = 3, .label = "[simulation]"};
  return static_cast<int>(std::get<long long>(params::parse_value(*n, *spec, ctx)));
}

// What a material table starts from: a preset or a material file (`from`),
// whose keys the table's own override. Fills `file` when it is a file.
toml::table material_base(const std::string& name, const toml::table& user, int dimension,
                          const std::filesystem::path& base_dir, std::optional<MaterialFile>& file) {
  const auto& common = scenario_schema::material_common();
  const ParseContext ctx{.dimension = dimension, .label = fmt::format("[materials.{}]", name)};
  const toml::node* p = user.get("preset");
  const toml::node* f = user.get("from");
  if (p && f)
    throw InputError(
        params::location_of(f->source()),
        fmt::format("[materials.{}]: give either preset or from (a material file), not both", name));
  if (p) {
    const std::string preset = std::get<std::string>(params::parse_value(*p, *common.find("preset"), ctx));
    // Parsed afresh: a copied toml++ node loses its place in the file.
    const LibraryMaterial* lib = find_library_material(preset);
    file = parse_material_file(lib->text, lib->file.path);
    return file->material;
  }
  if (f) {
    const std::filesystem::path given(
        std::get<std::string>(params::parse_value(*f, *common.find("from"), ctx)));
    file =
        read_material_file(given.is_absolute() ? given : base_dir / given, params::location_of(f->source()));
    return file->material;
  }
  return {};
}

MaterialSpec load_material(const std::string& name, const toml::table& user, int dimension,
                           const std::filesystem::path& base_dir) {
  // A preset or a material file supplies the values; the user's keys override them.
  std::optional<MaterialFile> file;
  toml::table merged = material_base(name, user, dimension, base_dir, file);
  for (auto&& [k, v] : user) merged.insert_or_assign(k, v);

  const auto& common = scenario_schema::material_common();
  ParseContext ctx{.dimension = dimension, .label = fmt::format("[materials.{}]", name)};
  std::string model = "newtonian";
  // The node with its place in a file: the table's own, or the material file's.
  const toml::node* model_node = user.get("model");
  if (!model_node && file) model_node = file->material.get("model");
  if (!model_node) model_node = merged.get("model");
  if (model_node) model = std::get<std::string>(params::parse_value(*model_node, *common.find("model"), ctx));
  const ModelInfo* info = find_material_model(model);

  const params::Schema& schema = scenario_schema::material(model);
  ctx.unknown_key_hint = [&](std::string_view key) -> std::string {
    for (const auto& other : material_models()) {
      if (other.name != model && other.schema().find(key))
        return fmt::format(" ('{}' is a parameter of model '{}', but this material uses model '{}')", key, other.name, model);
    }
    return {};
  };

  // The merged table's nodes are copies, which toml++ makes without their
  // place in the file: the material file's keys and the user's own are
  // checked first, where a fault can still name its line, and keep their
  // lines in the values (`mpsoil check` shows where each came from).
  if (file) {
    // The file on its own: every key known, in range, the required ones
    // there, each fault at its line in the file.
    ParseContext file_ctx = ctx;
    file_ctx.label = fmt::format("[material] of {} (from [materials.{}])", file->path.string(), name);
    (void)params::parse_table(file->material, schema, file_ctx);
  }
  for (auto&& [key, node] : user)
    if (const params::ParamSpec* spec = schema.find(key.str())) (void)params::parse_value(node, *spec, ctx);
  ParamValues values = params::parse_table(merged, schema, ctx);
  values.set_table_location(params::location_of(user.source()));
  const auto keep_lines = [&](const toml::table& t) {
    for (auto&& [key, node] : t)
      if (values.has(std::string(key.str())))
        values.set(std::string(key.str()), values.get(std::string(key.str())),
                   params::location_of(node.source()), false);
  };
  if (file) keep_lines(file->material);
  keep_lines(user);
  MaterialSpec m;
  m.name = name;
  m.model = model;
  m.where = params::location_of(user.source());
  if (!values.has("density"))
    throw InputError(m.where, fmt::format("[materials.{}]: the required key 'density' is missing (a density [kg/m^3]); "
                                          "give it, or start from a preset ({})",
                                          name, fmt::join(scenario_schema::material_preset_names(), ", ")));
  m.density = values.real("density");
  m.surface_tension = values.real("surface_tension");
  m.instance = info->create(values);
  m.model_params = std::move(values);
  if (file) {
    m.from_file = file->path.string();
    m.calibrated_scheme = file->calibrated_scheme;
    m.calibration_converged = file->calibration_converged;
  }
  return m;
}

unsigned parse_open_faces(const std::vector<std::string>& faces) {
  unsigned mask = 0;
  for (const auto& f : faces) {
    const int axis = f[1] - 'x';
    mask |= 1u << (2 * axis + (f[0] == '+' ? 1 : 0));
  }
  return mask;
}

// A mesh body: its file (relative to the scenario's folder), unit and
// transform; the mesh is read, checked and placed here so that every problem
// shows at load, before any particle is made.
void load_mesh_body(BodySpec& b, const ParamValues& v, const Scenario& sc, const std::filesystem::path& base_dir,
                    const std::string& label) {
  if (sc.dimension != 3)
    throw InputError(v.where("shape"), fmt::format("{}: shape = \"mesh\" needs a 3-D scenario (dimension = 3)", label));
  b.mesh_file_given = v.string("file");
  const std::filesystem::path given(b.mesh_file_given);
  const std::filesystem::path file = given.is_absolute() ? given : base_dir / given;
  const std::string& unit = v.string("unit");
  try {
    b.mesh_transform.unit = units::parse_as("1 " + unit, units::kLength);
  } catch (const units::UnitError& e) {
    throw InputError(v.where("unit"), fmt::format("{}: unit = \"{}\" is not a length unit ({}); e.g. \"mm\", \"m\", "
                                                  "\"in\"",
                                                  label, unit, e.what()));
  }
  b.mesh_transform.scale = v.real("scale");
  b.mesh_transform.rotation_deg = to_vec3(v.vector("rotation"));
  b.mesh_transform.translation = to_vec3(v.vector("translation"));
  try {
    b.mesh = std::make_shared<const ImportedMesh>(import_mesh(file, b.mesh_transform, v.boolean("allow_open_mesh")));
  } catch (const InputError& e) {
    throw InputError(v.where("file"), fmt::format("{}: mesh file '{}': {}", label, b.mesh_file_given, e.what()));
  }
}

BodySpec load_body(const toml::table& t, const Scenario& sc, std::size_t index, const std::filesystem::path& base_dir) {
  const SourceLocation where = params::location_of(t.source());
  const std::string label0 = fmt::format("body #{}", index + 1);
  const toml::node* shape_node = t.get("shape");
  if (!shape_node)
    throw InputError(where, fmt::format("{}: the required key 'shape' is missing; allowed: {}", label0,
                                        fmt::join(scenario_schema::shape_names(), ", ")));
  ParseContext ctx{.dimension = sc.dimension, .label = label0};
  const std::string shape =
      std::get<std::string>(params::parse_value(*shape_node, *scenario_schema::body_common().find("shape"), ctx));
  if (const toml::node* n = t.get("name"); n && n->is_string())
    ctx.label = fmt::format("body '{}'", printable(n->as_string()->get()));
  ctx.unknown_key_hint = [&](std::string_view key) -> std::string {
    for (const auto& other : scenario_schema::shape_names()) {
      if (other != shape && scenario_schema::shape_keys(other).find(key))
        return fmt::format(" ('{}' is a key of shape '{}', but this body is a '{}')", key, other, shape);
    }
    return {};
  };
  const auto& schema = scenario_schema::body(shape);
  const ParamValues v = params::parse_table(t, schema, ctx);

  BodySpec b;
  b.where = where;
  b.name = v.string("name");
  const std::string& role = v.string("role");
  b.role = role == "fluid" ? BodyRole::Fluid : role == "fixed_wall" ? BodyRole::FixedWall : BodyRole::MovingWall;
  const std::string& material = v.string("material");
  std::vector<std::string> names;
  for (const auto& m : sc.materials) names.push_back(m.name);
  auto it = std::find(names.begin(), names.end(), material);
  if (it == names.end())
    throw InputError(v.where("material"),
                     fmt::format("{}: material '{}' is not defined{}; defined materials: {}", ctx.label, material,
                                 params::did_you_mean(material, names), names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "))));
  b.material = static_cast<std::size_t>(it - names.begin());

  b.shape = shape == "box"        ? ShapeKind::Box
            : shape == "cylinder" ? ShapeKind::Cylinder
            : shape == "sphere"   ? ShapeKind::Sphere
                                  : ShapeKind::Mesh;
  if (b.shape == ShapeKind::Mesh) {
    load_mesh_body(b, v, sc, base_dir, ctx.label);
  } else if (b.shape == ShapeKind::Box) {
    b.min = to_vec3(v.vector("min"));
    b.max = to_vec3(v.vector("max"));
    for (int a = 0; a < sc.dimension; ++a)
      if (!(b.min[a] < b.max[a]))
        throw InputError(v.where("max"), fmt::format("{}: max must exceed min on every axis; on axis {} min = {} m, max = {} m",
                                                     ctx.label, "xyz"[a], b.min[a], b.max[a]));
  } else {
    b.center = to_vec3(v.vector("center"));
    b.radius = v.real("radius");
    if (b.shape == ShapeKind::Cylinder) {
      b.height = v.real("height");
      b.axis = v.string("axis")[0] - 'x';
    }
  }

  const bool is_wall = b.role != BodyRole::Fluid;
  const std::string& wall = v.string("wall");
  b.wall_form = wall == "container" ? WallForm::Container : WallForm::Solid;
  b.open_faces = parse_open_faces(v.list("open_faces"));
  b.wall_layers = static_cast<int>(v.integer("wall_layers"));
  if (!is_wall) {
    for (const char* key : {"wall", "open_faces", "wall_layers", "dummy_layers", "slip"})
      if (!v.is_default(key) && v.has(key))
        throw InputError(v.where(key), fmt::format("{}: '{}' applies to walls only, and this body's role is 'fluid'", ctx.label, key));
  }
  if (b.wall_form == WallForm::Container && b.shape != ShapeKind::Box)
    throw InputError(v.where("wall"), fmt::format("{}: wall = \"container\" needs shape = \"box\" (got '{}')", ctx.label, shape));
  if (b.wall_form != WallForm::Container && !v.list("open_faces").empty())
    throw InputError(v.where("open_faces"), fmt::format("{}: open_faces applies to wall = \"container\" only", ctx.label));
  for (const auto& f : v.list("open_faces"))
    if (f[1] - 'x' >= sc.dimension)
      throw InputError(v.where("open_faces"), fmt::format("{}: face '{}' does not exist in a {}-D scenario", ctx.label, f, sc.dimension));

  const double r_max = std::max(sc.radius_number_density, sc.radius_laplacian) / sc.spacing;
  b.dummy_layers = v.has("dummy_layers") ? static_cast<int>(v.integer("dummy_layers"))
                                         : std::max(0, static_cast<int>(std::floor(r_max + 1e-9)) - b.wall_layers);
  b.free_slip = v.string("slip") == "free_slip";
  b.velocity = v.has("velocity") ? to_vec3(v.vector("velocity")) : Vec3{0, 0, 0};
  if (b.role == BodyRole::FixedWall && norm(b.velocity) > 0.0)
    throw InputError(v.where("velocity"), fmt::format("{}: a fixed_wall cannot have a velocity; use role = \"moving_wall\"", ctx.label));
  if (v.has("motion")) {
    if (b.role != BodyRole::MovingWall)
      throw InputError(v.where("motion"), fmt::format("{}: 'motion' prescribes the velocity of a moving_wall, and this "
                                                      "body's role is '{}'", ctx.label, role));
    if (v.has("velocity"))
      throw InputError(v.where("motion"), fmt::format("{}: give either 'velocity' (constant) or 'motion' (a table in "
                                                      "time), not both", ctx.label));
    for (const auto& row : v.table_rows("motion"))
      b.motion.push_back({row[0], to_vec3(std::vector<double>(row.begin() + 1, row.end()))});
  }
  return b;
}

// The domain: given, or the bodies' bounding box grown by its size on
// every side (room for a splash, while a runaway particle is still caught).
// The box a body's particles fill, with a container's wall layers.
std::pair<Vec3, Vec3> body_bounds(const BodySpec& b, const Scenario& sc) {
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  const double thick = (b.role == BodyRole::Fluid) ? 0.0 : (b.wall_layers + b.dummy_layers) * sc.spacing;
  for (int a = 0; a < sc.dimension; ++a) {
    double blo, bhi;
    if (b.shape == ShapeKind::Box) {
      blo = b.min[a];
      bhi = b.max[a];
    } else if (b.shape == ShapeKind::Mesh) {
      blo = b.mesh->lo[a];
      bhi = b.mesh->hi[a];
    } else if (b.shape == ShapeKind::Sphere || a != b.axis) {
      blo = b.center[a] - b.radius;
      bhi = b.center[a] + b.radius;
    } else {
      blo = b.center[a];
      bhi = b.center[a] + b.height;
    }
    if (b.wall_form == WallForm::Container) {
      blo -= thick;
      bhi += thick;
    }
    lo[a] = blo;
    hi[a] = bhi;
  }
  return {lo, hi};
}

// A [domain] given by hand must hold every body: a particle outside it
// would stop the run at its first step.
void check_bodies_inside_domain(const Scenario& sc, const ParamValues& dv) {
  const char* axes = "xyz";
  for (const auto& b : sc.bodies) {
    const auto [lo, hi] = body_bounds(b, sc);
    for (int a = 0; a < sc.dimension; ++a) {
      if (sc.domain.periodic[a]) continue;  // a periodic wall box runs through the period
      const double slack = 1e-9 * std::max(1.0, std::abs(sc.domain.max[a] - sc.domain.min[a]));
      if (lo[a] < sc.domain.min[a] - slack || hi[a] > sc.domain.max[a] + slack)
        throw InputError(
            b.where,
            fmt::format("body '{}' reaches from {:g} to {:g} m along {}{}, outside the [domain] "
                        "({:g} .. {:g} m, {}): its particles would leave the domain at once; make "
                        "the domain larger, or leave min and max out to have it sized from the bodies",
                        printable(b.name), lo[a], hi[a], axes[a],
                        b.role != BodyRole::Fluid && b.wall_form == WallForm::Container
                            ? " with its wall layers"
                            : "",
                        sc.domain.min[a], sc.domain.max[a], dv.where(dv.has("min") ? "min" : "max").str()));
    }
  }
}

void resolve_domain(Scenario& sc, const ParamValues& dv) {
  const int dim = sc.dimension;
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  for (int a = 0; a < dim; ++a) {
    lo[a] = std::numeric_limits<double>::infinity();
    hi[a] = -std::numeric_limits<double>::infinity();
  }
  for (const auto& b : sc.bodies) {
    const auto [blo, bhi] = body_bounds(b, sc);
    for (int a = 0; a < dim; ++a) {
      lo[a] = std::min(lo[a], blo[a]);
      hi[a] = std::max(hi[a], bhi[a]);
    }
  }
  const bool has_min = dv.has("min"), has_max = dv.has("max");
  for (int a = 0; a < dim; ++a) {
    const double grow = 1.0 * (hi[a] - lo[a]);
    sc.domain.min[a] = has_min ? dv.vector("min")[a] : lo[a] - grow;
    sc.domain.max[a] = has_max ? dv.vector("max")[a] : hi[a] + grow;
    if (!(sc.domain.min[a] < sc.domain.max[a]))
      throw InputError(dv.where("max"), fmt::format("[domain]: max must exceed min on axis {}", "xyz"[a]));
  }
  for (const auto& axis : dv.list("periodic")) {
    const int a = axis[0] - 'x';
    if (a >= dim)
      throw InputError(dv.where("periodic"), fmt::format("[domain]: axis '{}' does not exist in a {}-D scenario", axis, dim));
    if (!has_min || !has_max)
      throw InputError(dv.where("periodic"),
                       "[domain]: a periodic axis needs min and max, which set the period (max - min)");
    sc.domain.periodic[a] = true;
    // A particle must not see two images of one neighbour: the neighbour
    // search needs its radius within half the period (neighbors/cell_grid.hpp).
    const double period = sc.domain.max[a] - sc.domain.min[a];
    const double radius = std::max(sc.radius_number_density, sc.radius_laplacian);
    if (period < 2 * radius)
      throw InputError(
          dv.where("periodic"),
          fmt::format("[domain]: the period along {} (max - min = {:g} m, {:g} l0) is shorter than twice "
                      "the largest search radius ({:g} m, {:g} l0), so a particle would see two images "
                      "of one neighbour; make the domain at least {:g} m long on that axis",
                      axis, period, period / sc.spacing, radius, radius / sc.spacing, 2 * radius));
  }
  if (has_min || has_max) check_bodies_inside_domain(sc, dv);
}

// For a key unknown in [section] that another section declares (the
// consistent scheme's keys were in [solver] before they got [consistent]).
std::string key_of_other_section(std::string_view key, const std::string& section) {
  std::vector<std::string> owners;
  for (const params::Schema* other : scenario_schema::section_schemas())
    if (other->name != section && other->find(key)) owners.push_back(fmt::format("[{}]", other->name));
  if (owners.empty()) return {};
  return fmt::format(" ('{}' is a key of {})", key, fmt::join(owners, ", "));
}

// What a scheme does to the same soil, measured (docs/VERIFICATION.md,
// calibration_refit_*), for the warnings below.
constexpr const char* kSchemeConsequence =
    "for q_u = 60 kPa the paper's soil needs eta_p = 18851 Pa*s under the consistent scheme and "
    "30950 Pa*s under the classic one at l0 = 3 mm; docs/VERIFICATION.md, calibration_refit_*";

// A material calibrated under one scheme and run under another is another
// soil; one whose calibration did not converge is not the fitted one; a
// Bingham soil under the classic scheme is not the soil the lab tests
// (which run the consistent scheme) describe.
void warn_about_scheme_and_materials(Scenario& sc) {
  std::vector<bool> flowing(sc.materials.size(), false);
  for (const BodySpec& b : sc.bodies)
    if (b.role == BodyRole::Fluid && b.material < flowing.size()) flowing[b.material] = true;
  for (const InletSpec& in : sc.inlets)
    if (in.material < flowing.size()) flowing[in.material] = true;
  for (std::size_t k = 0; k < sc.materials.size(); ++k) {
    const MaterialSpec& m = sc.materials[k];
    if (!m.calibrated_scheme.empty() && m.calibrated_scheme != sc.scheme)
      sc.warnings.push_back(fmt::format(
          "material '{}' (from {}) was calibrated under the {} scheme, and this scenario runs the {} scheme: "
          "the same parameters make another soil ({}); run it with [solver] scheme = \"{}\", or calibrate "
          "it under the {} scheme",
          m.name, m.from_file, m.calibrated_scheme, sc.scheme, kSchemeConsequence, m.calibrated_scheme,
          sc.scheme));
    else if (sc.scheme == "classic" && flowing[k] && m.instance && m.instance->shear_dependent())
      sc.warnings.push_back(fmt::format(
          "material '{}' ({}) runs under the classic scheme, which is not a soil solver: the same parameters "
          "make another soil than the one `mpsoil uct` and `mpsoil calibrate` describe ({}), and a Bingham "
          "soil under it does not come to rest; use [solver] scheme = \"consistent\"",
          m.name, m.model, kSchemeConsequence));
    if (!m.from_file.empty() && !m.calibration_converged)
      sc.warnings.push_back(
          fmt::format("material '{}' (from {}): its calibration did not converge (see [calibrated] "
                      "in the file); these are the closest trial's values",
                      m.name, m.from_file));
  }
}

// A fluid under gravity with no wall at all falls out of the domain: refuse
// it before the run instead of stopping it at the first escaped particle.
void check_fluid_is_held(const Scenario& sc, const SourceLocation& where) {
  const bool has_fluid = std::any_of(sc.bodies.begin(), sc.bodies.end(), [](const BodySpec& b) { return b.role == BodyRole::Fluid; });
  const bool has_wall = std::any_of(sc.bodies.begin(), sc.bodies.end(), [](const BodySpec& b) { return b.role != BodyRole::Fluid; });
  bool periodic_along_gravity = false;
  for (int a = 0; a < sc.dimension; ++a)
    if (sc.gravity[a] != 0.0 && sc.domain.periodic[a]) periodic_along_gravity = true;
  if (has_fluid && !has_wall && norm(sc.gravity) > 0.0 && !periodic_along_gravity)
    throw InputError(where, "the fluid bodies are under gravity but no wall holds them: add a fixed_wall body (e.g. "
                            "wall = \"container\" around the fluid) or set simulation.gravity = [0, ...]");
}

}  // namespace

toml::table parse_scenario_toml(std::string_view text, const std::string& source_name) {
  try {
    return toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw InputError(params::location_of(e.source()), fmt::format("invalid TOML: {}", e.description()));
  }
}

Scenario load_scenario_text(std::string_view text, const std::string& source_name,
                            const std::vector<std::string>& overrides) {
  toml::table root = parse_scenario_toml(text, source_name);
  apply_overrides(root, overrides);
  return load_scenario_table(root, text, source_name);
}

Scenario load_scenario_table(const toml::table& root, std::string_view text, const std::string& source_name) {
  Scenario sc;
  sc.source_text = std::string(text);
  sc.name = std::filesystem::path(source_name).stem().string();

  for (auto&& [k, v] : root) {
    const std::string key(k.str());
    const auto& allowed = scenario_schema::top_level_sections();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      throw InputError(params::location_of(k.source()),
                       fmt::format("unknown section '{}'{}; valid sections: {}", key, params::did_you_mean(key, allowed),
                                   fmt::join(allowed, ", ")));
  }

  const toml::table* sim = sub_table(root, "simulation", source_name);
  if (!sim) throw InputError(SourceLocation{source_name}, "the [simulation] section is missing (it needs at least dimension, particle_spacing and end_time)");
  sc.dimension = read_dimension(*sim);
  const int dim = sc.dimension;

  auto parse_section = [&](const params::Schema& schema) {
    const toml::table empty;
    const toml::table* t = sub_table(root, schema.name, source_name);
    ParseContext ctx{.dimension = dim, .label = fmt::format("[{}]", schema.name)};
    ctx.unknown_key_hint = [&](std::string_view key) { return key_of_other_section(key, schema.name); };
    ParamValues v = params::parse_table(t ? *t : empty, schema, ctx);
    if (!t) v.set_table_location(SourceLocation{source_name});
    sc.sections.emplace_back(schema.name, v);
    return v;
  };

  const ParamValues simv = parse_section(scenario_schema::simulation());
  sc.spacing = simv.real("particle_spacing");
  sc.end_time = simv.real("end_time");
  sc.threads = static_cast<int>(simv.integer("threads"));
  if (simv.has("gravity")) {
    sc.gravity = to_vec3(simv.vector("gravity"));
  } else {
    sc.gravity = {0, 0, 0};
    sc.gravity[static_cast<std::size_t>(dim - 1)] = -9.81;
  }

  const ParamValues mpsv = parse_section(scenario_schema::mps());
  sc.radius_number_density = mpsv.real("radius_number_density") * sc.spacing;
  sc.radius_laplacian = mpsv.real("radius_laplacian") * sc.spacing;

  const ParamValues outv = parse_section(scenario_schema::output());
  sc.frame_interval = outv.has("frame_interval") ? outv.real("frame_interval") : sc.end_time / 50.0;

  const ParamValues tsv = parse_section(scenario_schema::time_step());
  sc.time_step.courant = tsv.real("courant");
  sc.time_step.dt_max = tsv.has("dt_max") ? tsv.real("dt_max") : sc.frame_interval;
  sc.time_step.dt_min = tsv.real("dt_min");
  sc.time_step.dt_initial = tsv.has("dt_initial") ? tsv.real("dt_initial") : 0.0;
  if (!(sc.time_step.dt_min <= sc.time_step.dt_max))
    throw InputError(tsv.where(tsv.is_default("dt_min") ? "dt_max" : "dt_min"),
                     fmt::format("[time_step]: dt_min = {:g} s must not exceed dt_max = {:g} s", sc.time_step.dt_min,
                                 sc.time_step.dt_max));
  if (sc.time_step.dt_initial > 0 &&
      (sc.time_step.dt_initial < sc.time_step.dt_min || sc.time_step.dt_initial > sc.time_step.dt_max))
    throw InputError(tsv.where("dt_initial"), fmt::format("[time_step]: dt_initial = {:g} s lies outside [dt_min, dt_max] = "
                                                          "[{:g}, {:g}] s", sc.time_step.dt_initial, sc.time_step.dt_min,
                                                          sc.time_step.dt_max));

  const ParamValues solv = parse_section(scenario_schema::solver());
  sc.scheme = solv.string("scheme");
  // Every scheme's sections, whichever is chosen: a key mistyped in the
  // sections of the other scheme is still an error, and one key switches.
  for (const SchemeInfo& info : solver_schemes())
    for (const params::Schema* section : info.sections()) parse_section(*section);
  const SchemeInfo& scheme = *find_solver_scheme(sc.scheme);

  const ParamValues stv = parse_section(surface_tension_schema());
  sc.surface_tension = read_surface_tension_settings(stv);
  if (sc.surface_tension.enabled && !scheme.surface_tension)
    // Measured (docs/VERIFICATION.md, surface tension): with p = 0 fixed on
    // its surface particles the classic step loses about a quarter of the
    // Laplace pressure of a droplet and sheds the corners of a square one.
    throw InputError(
        stv.where("enabled"),
        fmt::format("[surface_tension] enabled = true needs [solver] scheme = {}: the {} scheme's "
                    "p = 0 surface condition loses about a quarter of the Laplace pressure sigma "
                    "kappa (see solver/surface_tension.hpp)",
                    schemes_supporting(&SchemeInfo::surface_tension), sc.scheme));

  const ParamValues dv = parse_section(scenario_schema::domain());

  if (const toml::table* mats = sub_table(root, "materials", source_name)) {
    for (auto&& [k, v] : *mats) {
      const std::string name(k.str());
      if (!v.is_table())
        throw InputError(params::location_of(k.source()),
                         fmt::format("materials.{} must be a table: [materials.{}] with model, density, ...", name, name));
      sc.materials.push_back(
          load_material(name, *v.as_table(), dim, std::filesystem::path(source_name).parent_path()));
      const MaterialSpec& m = sc.materials.back();
      if (m.instance && m.instance->stress_memory() && !scheme.stress_memory)
        throw InputError(
            m.where, fmt::format("material '{}' (model {}) carries an elastic stress, which "
                                 "needs [solver] scheme = {}; this scenario runs the {} scheme",
                                 m.name, m.model, schemes_supporting(&SchemeInfo::stress_memory), sc.scheme));
    }
  }

  const toml::node* bodies = root.get("bodies");
  if (!bodies) throw InputError(SourceLocation{source_name}, "no bodies: add at least one [[bodies]] table");
  const toml::array* arr = bodies->as_array();
  if (!arr || !arr->is_array_of_tables())
    throw InputError(params::location_of(bodies->source()), "'bodies' must be an array of tables: write each body as [[bodies]]");
  std::set<std::string> names;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    BodySpec b = load_body(*arr->get(i)->as_table(), sc, i, std::filesystem::path(source_name).parent_path());
    if (!names.insert(b.name).second)
      throw InputError(b.where, fmt::format("body name '{}' is used twice; names must be unique", b.name));
    sc.bodies.push_back(std::move(b));
  }
  resolve_domain(sc, dv);
  check_fluid_is_held(sc, SourceLocation{source_name});
  load_inlets_and_outlets(root, sc, source_name);
  load_probes(root, sc);
  warn_about_scheme_and_materials(sc);
  return sc;
}

Scenario load_scenario_file(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  Scenario sc = load_scenario_text(read_input_file(path, InputKind::Scenario), path.string(), overrides);
  sc.source_path = path;
  return sc;
}

}  // namespace mpsoil
