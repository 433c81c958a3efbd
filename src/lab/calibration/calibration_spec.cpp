#include "lab/calibration/calibration_spec.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "lab/calibration/free_parameters.hpp"
#include "lab/calibration/joint_calibration.hpp"
#include "lab/uct/uct_test.hpp"
#include "params/closest.hpp"
#include "params/toml_parse.hpp"

namespace mpsoil::calibration {

using namespace params;
namespace u = units;

namespace {
// "plastic_viscosity 1e3 ... 1e5 Pa*s, ..." from the models' declarations.
std::string default_bounds_text() {
  std::string text;
  for (const Calibratable& c : calibratable_parameters())
    text += fmt::format("{}{} {:g} ... {:g}{}{}", text.empty() ? "" : ", ", c.name, c.lower * c.unit_scale,
                        c.upper * c.unit_scale, c.unit.empty() ? "" : " ", c.unit);
  return text;
}
}  // namespace

const Schema& calibrate_schema() {
  static const Schema s{
      .name = "calibrate",
      .doc =
          "Back-calculation of material parameters (`mpsoil calibrate`): the lab test of this file (`test`, "
          "the UCT by default) is run with the free parameters varied until it matches the target. A "
          "calibration file is the test's file with this table; `[calibrate.bounds]` gives `name = [lower, "
          "upper]` per free parameter (defaults: " +
          default_bounds_text() +
          "; each parameter as its material model declares it); `[calibrate.for_each]` gives one key with a "
          "list or range of values "
          "(as in [sweep.vary]) and runs one calibration per value (e.g. per particle size). One free "
          "parameter and a strength target: a root finder on log q_u that starts from the soil's value, "
          "steps "
          "along q_u ~ eta_p (~ 1/C_y, ~ tau_y) until it brackets the target, then runs Brent-Dekker; "
          "otherwise "
          "NLopt minimises the objective of `optimizer`. `[[calibrate.targets]]` (below) makes it a joint "
          "calibration: several measurements, each of the test at its own settings, fitted at once by "
          "weighted least squares, with confidence intervals and what the data do not determine "
          "(docs/joint-calibration.md).",
      .params = {
          trials::lab_test_param(),
          with_default_note(real("target_strength", u::kPressure, std::nullopt, greater_than(0.0),
                                 "target unconfined compressive strength q_u"),
                            "none (give this or target_curve)"),
          with_default_note(real("target_failure_strain", u::kDimensionless, std::nullopt,
                                 Range{.min = 0.0, .max = 0.9, .min_inclusive = false},
                                 "target strain at q_u, eps_f (with target_strength)"),
                            "none"),
          with_default_note(
              text("target_curve", std::nullopt,
                   "CSV of a measured stress-strain curve to fit, relative to the file: a header with units "
                   "(`strain [%],stress [kPa]`; docs/measured-curves.md), strictly increasing strain; "
                   "objective: RMS gap / peak stress"),
              "none"),
          choice_list("free", {"plastic_viscosity"}, calibratable_names(),
                      "the parameters to fit; every other keeps its [uct] or material value"),
          boolean("fix_yield_stress", true,
                  "the paper's method: tau_y = the target q_u (or the target curve's peak) in every trial"),
          real("tolerance", u::kDimensionless, 0.01, Range{.min = 0.0, .max = 0.5, .min_inclusive = false},
               "stop when |q_u / target - 1| is at most this"),
          real("strain_tolerance", u::kDimensionless, 0.05,
               Range{.min = 0.0, .max = 1.0, .min_inclusive = false},
               "with target_failure_strain: stop when |eps_f / target - 1| is at most this, too"),
          real("curve_tolerance", u::kDimensionless, 0.02,
               Range{.min = 0.0, .max = 1.0, .min_inclusive = false},
               "with target_curve: stop when the RMS gap / peak target stress is at most this"),
          real("failure_strain_weight", u::kDimensionless, 1.0, at_least(0.0),
               "weight of the eps_f error in the objective (q_u error)^2 + w (eps_f error)^2"),
          with_default_note(
              integer("max_trials", 12, between(2, 1000), "the most simulations the calibration may run"),
              "12; with targets: 20, or 2 (free + 1) per distinct target setting if that is more"),
          real("difference_step", u::kDimensionless, 0.05,
               Range{.min = 0.0, .max = 0.5, .min_inclusive = false},
               "with targets: the finite-difference step of the sensitivities, in the log of a parameter "
               "on a log scale (0.05: 5 %), else as a share of its bounds' width"),
          real("step_tolerance", u::kDimensionless, 0.01,
               Range{.min = 0.0, .max = 0.5, .min_inclusive = false},
               "with targets: stop when the next step would move no parameter by more than this (same "
               "measure as difference_step)"),
          choice("optimizer", "auto", {"auto", "bobyqa", "cobyla", "sbplx", "neldermead"},
                 "NLopt's derivative-free method for several parameters or a curve target; auto: bobyqa for "
                 "two or more parameters, cobyla for one"),
      }};
  return s;
}

namespace {

FreeParameter make_free(const Calibratable& c, const std::string& section) {
  return FreeParameter{c, section};
}

void read_bounds(const toml::table& bounds, std::vector<FreeParameter>& free, const Schema& section) {
  std::vector<std::string> free_names;
  for (const FreeParameter& f : free) free_names.push_back(f.name);
  for (const auto& [key, node] : bounds) {
    const std::string name(key.str());
    const SourceLocation where = location_of(node.source());
    auto it = std::find_if(free.begin(), free.end(), [&](const FreeParameter& f) { return f.name == name; });
    if (it == free.end()) {
      if (find_calibratable(name))
        throw InputError(where, fmt::format("[calibrate.bounds]: '{}' is not free (free = [{}]); add it to "
                                            "free or drop its bounds",
                                            name, fmt::join(free_names, ", ")));
      throw InputError(where, fmt::format("[calibrate.bounds]: unknown parameter '{}'{}; calibratable: {}",
                                          name, did_you_mean(name, calibratable_names()),
                                          fmt::join(calibratable_names(), ", ")));
    }
    const toml::array* arr = node.as_array();
    if (!arr || arr->size() != 2)
      throw InputError(where,
                       fmt::format("[calibrate.bounds]: {} must be [lower, upper], e.g. [\"1000 Pa*s\", "
                                   "\"1e5 Pa*s\"]",
                                   name));
    const ParamSpec* spec = section.find(name);
    ParamSpec bound = *spec;
    bound.range = Range{};  // checked below, as a pair
    const ParseContext ctx{.dimension = 3, .label = "[calibrate.bounds]"};
    const double lo = std::get<double>(parse_value(*arr->get(0), bound, ctx));
    const double hi = std::get<double>(parse_value(*arr->get(1), bound, ctx));
    if (!(lo < hi))
      throw InputError(where,
                       fmt::format("[calibrate.bounds]: {} = [{:g}, {:g}] is {}: the lower bound must be "
                                   "below the upper one",
                                   name, lo, hi, lo == hi ? "empty" : "reversed"));
    if (!spec->range.contains(lo) || !spec->range.contains(hi))
      throw InputError(where,
                       fmt::format("[calibrate.bounds]: {} = [{:g}, {:g}] leaves the allowed range {} of "
                                   "[{}] {}",
                                   name, lo, hi, spec->range.str(), section.name, name));
    if (it->log_scale && lo <= 0)
      throw InputError(where,
                       fmt::format("[calibrate.bounds]: {} is searched on a log scale; its lower bound "
                                   "must be > 0",
                                   name));
    it->lower = lo;
    it->upper = hi;
  }
}

}  // namespace

CalibrationSpec read_calibration_spec(const trials::StudyInput& input) {
  toml::table table = input.lab_table();
  toml::table bounds;
  if (toml::node* b = table.get("bounds")) {
    if (!b->is_table())
      throw InputError(location_of(b->source()), "[calibrate]: bounds must be a table ([calibrate.bounds])");
    bounds = std::move(*b->as_table());
    table.erase("bounds");
  }
  toml::array targets;
  bool has_targets = false;
  if (toml::node* t = table.get("targets")) {
    has_targets = true;
    if (!t->is_array())
      throw InputError(location_of(t->source()),
                       "[calibrate]: targets must be an array of tables ([[calibrate.targets]])");
    targets = std::move(*t->as_array());
    table.erase("targets");
  }
  std::optional<sweep::SweepAxis> for_each;
  if (toml::node* fe = table.get("for_each")) {
    const toml::table* t = fe->as_table();
    if (!t || t->size() != 1)
      throw InputError(
          location_of(fe->source()),
          "[calibrate.for_each] must hold exactly one key with its values, e.g. particle_spacing = "
          "[\"3 mm\", \"2 mm\"]");
    for_each = sweep::read_sweep_axis(std::string(t->begin()->first.str()), t->begin()->second,
                                      "[calibrate.for_each]", *input.test);
    table.erase("for_each");
  }
  const ParamValues v =
      parse_table(table, calibrate_schema(), ParseContext{.dimension = 3, .label = "[calibrate]"});
  for (const char* key : {uct::kStrengthResult, uct::kFailureStrainResult})
    if (!input.test->find_result(key))
      throw InputError(v.where("test"),
                       fmt::format("[calibrate]: test '{}' reports no {}, and a calibration fits "
                                   "the strength q_u ({}) and eps_f ({})",
                                   input.test->name, key, uct::kStrengthResult, uct::kFailureStrainResult));
  CalibrationSpec s;
  s.test = input.test;
  const bool joint = has_targets;
  if (joint) {
    // The single-target keys have no meaning in a joint fit: refused, not ignored.
    for (const char* key : {"target_strength", "target_failure_strain", "target_curve", "tolerance",
                            "strain_tolerance", "curve_tolerance", "failure_strain_weight", "optimizer"})
      if (v.has(key) && !v.is_default(key))
        throw InputError(v.where(key),
                         fmt::format("[calibrate]: {} belongs to a calibration with one target; "
                                     "with [[calibrate.targets]] every measurement is a target "
                                     "of its own",
                                     key));
    if (v.boolean("fix_yield_stress") && !v.is_default("fix_yield_stress"))
      throw InputError(v.where("fix_yield_stress"),
                       "[calibrate]: fix_yield_stress fixes tau_y at one target's q_u; with "
                       "[[calibrate.targets]] fit it (free) or fix it in the test's section (yield_stress)");
  }
  if (v.has("target_strength")) s.target_qu = v.real("target_strength");
  if (v.has("target_failure_strain")) {
    if (!s.target_qu)
      throw InputError(
          v.where("target_failure_strain"),
          "[calibrate]: target_failure_strain needs target_strength (eps_f is the strain at q_u)");
    s.target_strain = v.real("target_failure_strain");
  }
  if (v.has("target_curve")) {
    if (s.target_qu)
      throw InputError(
          v.where("target_curve"),
          "[calibrate]: give either target_strength (and target_failure_strain) or target_curve, "
          "not both");
    s.target_curve_file = input.resolve(v.string("target_curve")).string();
    s.target_curve = uct::read_measured_curve(s.target_curve_file, "[calibrate] target_curve", true);
    if (s.target_curve.size() < 3)
      throw InputError(fmt::format("{}: a target curve needs at least 3 points ([calibrate] target_curve)",
                                   s.target_curve_file));
  }
  if (!joint && !s.target_qu && s.target_curve.empty())
    throw InputError(
        v.table_location(),
        "[calibrate]: no target: give target_strength (e.g. \"60 kPa\", or --target-strength) or "
        "target_curve (a CSV of strain, stress)");
  // The tested material's model declares what each free parameter is.
  const lab::LabCase base = input.load_test({});
  const MaterialSpec* tested = lab::tested_material(base);
  const std::string model = tested ? tested->model : std::string();
  for (const std::string& name : v.list("free")) {
    if (std::any_of(s.free.begin(), s.free.end(), [&](const FreeParameter& f) { return f.name == name; }))
      throw InputError(v.where("free"), fmt::format("[calibrate]: '{}' is listed twice in free", name));
    const Calibratable* c = find_calibratable(name, model);
    if (!c) {
      std::vector<std::string> own;
      for (const Calibratable& k : calibratable_parameters())
        if (find_calibratable(k.name, model)) own.push_back(k.name);
      throw InputError(v.where("free"),
                       fmt::format("[calibrate]: '{}' is no parameter of material '{}' (model {}); its "
                                   "calibratable parameters: {}",
                                   name, base.material, model, fmt::join(own, ", ")));
    }
    s.free.push_back(make_free(*c, input.test->name));
  }
  if (s.free.empty()) throw InputError(v.where("free"), "[calibrate]: free must name at least one parameter");
  read_bounds(bounds, s.free, input.test->schema());
  if (joint) s.targets = read_joint_targets(std::move(targets), input, s.free);
  if (!joint && v.boolean("fix_yield_stress")) {
    if (std::any_of(s.free.begin(), s.free.end(),
                    [](const FreeParameter& f) { return f.name == "yield_stress"; }))
      throw InputError(v.where("free"),
                       "[calibrate]: yield_stress is free, and fix_yield_stress = true fixes it at "
                       "the target; set fix_yield_stress = false to fit it");
    double peak = 0;
    for (const auto& [e, stress] : s.target_curve) peak = std::max(peak, stress);
    s.fixed_yield_stress = s.target_qu ? *s.target_qu : peak;
  }
  s.tolerance = v.real("tolerance");
  s.strain_tolerance = v.real("strain_tolerance");
  s.curve_tolerance = v.real("curve_tolerance");
  s.strain_weight = v.real("failure_strain_weight");
  s.max_trials = static_cast<int>(v.integer("max_trials"));
  s.difference_step = v.real("difference_step");
  s.step_tolerance = v.real("step_tolerance");
  if (joint) {
    const int least = minimum_joint_trials(s);
    if (v.is_default("max_trials"))
      s.max_trials = std::max(20, least);
    else if (s.max_trials < least)
      throw InputError(
          v.where("max_trials"),
          fmt::format("[calibrate]: max_trials = {} is below the {} simulations the least joint "
                      "fit of {} free parameters over {} distinct target settings needs (the "
                      "start and its finite differences, one step, the differences at the fit)",
                      s.max_trials, least, s.free.size(), least / (2 * static_cast<int>(s.free.size()) + 2)));
  }
  s.optimizer = v.string("optimizer");
  s.for_each = std::move(for_each);
  if (s.for_each)
    for (const FreeParameter& p : s.free)
      if (s.for_each->path == p.setting_path())
        throw InputError(v.where("free"), fmt::format("[calibrate]: {} is free and in for_each", p.name));
  if (s.for_each)
    for (const JointTarget& t : s.targets)
      for (const trials::Setting& set : t.settings)
        if (set.path == s.for_each->path)
          throw InputError(t.where, fmt::format("[[calibrate.targets]] '{}': sets {}, which for_each varies",
                                                t.name, set.path));
  if (s.optimizer == "auto") s.optimizer = s.free.size() >= 2 ? "bobyqa" : "cobyla";
  if (s.optimizer == "bobyqa" && s.free.size() < 2) s.optimizer = "cobyla";  // BOBYQA needs n >= 2
  return s;
}

}  // namespace mpsoil::calibration
