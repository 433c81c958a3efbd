#include "scenario/inflow_loader.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "core/printable.hpp"
#include "geometry/nozzle.hpp"
#include "params/closest.hpp"
#include "params/toml_parse.hpp"
#include "scenario/schema.hpp"
#include "solver/scheme.hpp"

namespace mpsoil {

namespace {

using params::ParamValues;
using params::ParseContext;

std::string point_text(const Vec3& p, int dim) {
  return fmt::format("[{}]", fmt::join(p.begin(), p.begin() + dim, ", "));
}

bool inside_domain(const Scenario& sc, const Vec3& p) {
  for (int a = 0; a < sc.dimension; ++a)
    if (!(p[a] >= sc.domain.min[a] && p[a] <= sc.domain.max[a])) return false;
  return true;
}

std::string domain_text(const Scenario& sc) {
  return fmt::format("{} .. {} m", point_text(sc.domain.min, sc.dimension),
                     point_text(sc.domain.max, sc.dimension));
}

// The tables of an array-of-tables key (absent: none), each with its label.
const toml::array* array_of_tables(const toml::table& root, std::string_view key) {
  const toml::node* n = root.get(key);
  if (!n) return nullptr;
  const toml::array* arr = n->as_array();
  if (!arr || !arr->is_array_of_tables())
    throw InputError(params::location_of(n->source()),
                     fmt::format("'{}' must be an array of tables: write each one as [[{}]]", key, key));
  return arr;
}

ParseContext context_for(const toml::table& t, const Scenario& sc, const char* kind, std::size_t index) {
  ParseContext ctx{.dimension = sc.dimension, .label = fmt::format("{} #{}", kind, index + 1)};
  if (const toml::node* n = t.get("name"); n && n->is_string())
    ctx.label = fmt::format("{} '{}'", kind, printable(n->as_string()->get()));
  return ctx;
}

InletSpec load_inlet(const toml::table& t, const Scenario& sc, std::size_t index) {
  const ParseContext ctx = context_for(t, sc, "inlet", index);
  const ParamValues v = params::parse_table(t, scenario_schema::inlet(), ctx);
  const std::string& label = ctx.label;
  const int dim = sc.dimension;
  InletSpec in;
  in.where = params::location_of(t.source());
  in.name = v.string("name");

  const std::string& material = v.string("material");
  std::vector<std::string> names;
  for (const auto& m : sc.materials) names.push_back(m.name);
  const auto it = std::find(names.begin(), names.end(), material);
  if (it == names.end())
    throw InputError(v.where("material"),
                     fmt::format("{}: material '{}' is not defined{}; defined materials: {}", label, material,
                                 params::did_you_mean(material, names),
                                 names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "))));
  in.material = static_cast<std::size_t>(it - names.begin());

  in.center = to_vec3(v.vector("center"));
  const Vec3 dir = to_vec3(v.vector("direction"));
  const double len = norm(dir);
  if (!(len > 0.0) || !std::isfinite(len))
    throw InputError(v.where("direction"),
                     fmt::format("{}: direction {} has no length; give a non-zero vector "
                                 "pointing downstream, e.g. [1, 0{}]",
                                 label, point_text(dir, dim), dim == 3 ? ", 0" : ""));
  in.direction = (1.0 / len) * dir;

  in.diameter = v.real("diameter");
  if (in.diameter < sc.spacing * (1.0 - 1e-9))
    throw InputError(v.where("diameter"),
                     fmt::format("{}: diameter = {:g} m is smaller than particle_spacing = {:g} m; "
                                 "allowed: diameter >= particle_spacing (the exit must hold at "
                                 "least one particle)",
                                 label, in.diameter, sc.spacing));
  if (v.has("speed") == v.has("speed_table"))
    throw InputError(
        v.has("speed") ? v.where("speed_table") : v.table_location(),
        fmt::format("{}: give either 'speed' (constant) or 'speed_table' (rows [t, U] in time){}", label,
                    v.has("speed") ? ", not both" : ""));
  if (v.has("speed")) {
    in.speed = v.real("speed");
  } else {
    for (const auto& row : v.table_rows("speed_table")) {
      in.speed_table.push_back({row[0], row[1]});
      in.speed = std::max(in.speed, row[1]);
    }
    if (!(in.speed > 0.0))
      throw InputError(v.where("speed_table"),
                       fmt::format("{}: every speed of speed_table is 0; the inlet would never emit", label));
  }
  in.start_time = v.real("start_time");
  in.end_time = v.has("end_time") ? v.real("end_time") : std::numeric_limits<double>::infinity();
  if (!(in.start_time < in.end_time))
    throw InputError(v.where("end_time"),
                     fmt::format("{}: end_time = {:g} s must come after start_time = {:g} s", label,
                                 in.end_time, in.start_time));
  const double r_max = std::max(sc.radius_number_density, sc.radius_laplacian);
  in.buffer_length = v.has("buffer_length") ? v.real("buffer_length") * sc.spacing : r_max;

  // The exit's lattice points and the end of the buffer must lie in the
  // domain: emitted particles start there, and one outside would stop the run.
  std::vector<Vec3> probes;
  for (const Vec3& q : exit_offsets(in.direction, in.diameter, sc.spacing, dim))
    probes.push_back(in.center + q);
  probes.push_back(in.center);
  probes.push_back(in.center + in.buffer_length * in.direction);
  for (const Vec3& p : probes)
    if (!inside_domain(sc, p))
      throw InputError(
          v.where("center"),
          fmt::format("{}: the nozzle (centre {} m, diameter {:g} m, buffer to {:g} m downstream) reaches "
                      "{} m, outside the domain {}; move it inside or enlarge [domain]",
                      label, point_text(in.center, dim), in.diameter, in.buffer_length, point_text(p, dim),
                      domain_text(sc)));
  return in;
}

OutletSpec load_outlet(const toml::table& t, const Scenario& sc, std::size_t index) {
  const ParseContext ctx = context_for(t, sc, "outlet", index);
  const ParamValues v = params::parse_table(t, scenario_schema::outlet(), ctx);
  OutletSpec out;
  out.where = params::location_of(t.source());
  out.name = v.string("name");
  out.min = to_vec3(v.vector("min"));
  out.max = to_vec3(v.vector("max"));
  bool overlaps = true;
  for (int a = 0; a < sc.dimension; ++a) {
    if (!(out.min[a] < out.max[a]))
      throw InputError(v.where("max"),
                       fmt::format("{}: the box is empty; max must exceed min on every axis, and on "
                                   "axis {} min = {:g} m, max = {:g} m",
                                   ctx.label, "xyz"[a], out.min[a], out.max[a]));
    overlaps = overlaps && out.min[a] < sc.domain.max[a] && out.max[a] > sc.domain.min[a];
  }
  if (!overlaps)
    throw InputError(v.where("min"),
                     fmt::format("{}: the box {} .. {} m lies outside the domain {}; it would never "
                                 "remove anything",
                                 ctx.label, point_text(out.min, sc.dimension),
                                 point_text(out.max, sc.dimension), domain_text(sc)));
  return out;
}

template <class Spec>
void refuse_duplicate_names(const std::vector<Spec>& specs, const char* kind) {
  std::set<std::string> seen;
  for (const auto& s : specs)
    if (!seen.insert(s.name).second)
      throw InputError(s.where,
                       fmt::format("{} name '{}' is used twice; names must be unique", kind, s.name));
}

}  // namespace

void load_inlets_and_outlets(const toml::table& root, Scenario& sc, const std::string& source_name) {
  (void)source_name;
  if (const toml::array* arr = array_of_tables(root, "inlets"))
    for (std::size_t i = 0; i < arr->size(); ++i)
      sc.inlets.push_back(load_inlet(*arr->get(i)->as_table(), sc, i));
  if (const toml::array* arr = array_of_tables(root, "outlets"))
    for (std::size_t i = 0; i < arr->size(); ++i)
      sc.outlets.push_back(load_outlet(*arr->get(i)->as_table(), sc, i));
  refuse_duplicate_names(sc.inlets, "inlet");
  refuse_duplicate_names(sc.outlets, "outlet");
  // Both schemes support them today; the check keeps a scheme that does
  // not (it keeps per-particle tables over the run) from dropping them.
  if (!find_solver_scheme(sc.scheme)->inflow && (!sc.inlets.empty() || !sc.outlets.empty())) {
    const bool inlet = !sc.inlets.empty();
    throw InputError(
        inlet ? sc.inlets.front().where : sc.outlets.front().where,
        fmt::format("{} '{}': inlets and outlets need [solver] scheme = {}; the {} "
                    "scheme does not support them",
                    inlet ? "inlet" : "outlet", inlet ? sc.inlets.front().name : sc.outlets.front().name,
                    schemes_supporting(&SchemeInfo::inflow), sc.scheme));
  }
}

}  // namespace mpsoil
