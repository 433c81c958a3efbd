#include "lab/trials/study_input.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/input_file.hpp"
#include "params/toml_parse.hpp"
#include "scenario/loader.hpp"
#include "scenario/overrides.hpp"

namespace mpsoil::trials {

namespace fs = std::filesystem;

std::string exact_text(double value) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, res.ptr);
}

fs::path StudyInput::resolve(const fs::path& p) const {
  if (p.is_absolute() || !file) return p;
  return file->parent_path() / p;
}

lab::LabCase StudyInput::load_test(const std::vector<Setting>& settings) const {
  std::vector<std::string> all = test_overrides;
  for (const Setting& s : settings) all.push_back(s.path + "=" + s.value);
  return test->load(text, source_name, all);
}

params::ParamSpec lab_test_param() {
  std::string doc = "the lab test that every trial runs (its command and input section):";
  for (const lab::LabTestInfo& t : lab::lab_tests()) doc += " " + t.name + ", " + t.doc + ";";
  doc.back() = '.';
  return params::choice("test", "uct", lab::lab_test_names(), doc);
}

namespace {
// The lab table's `test`, checked as its schema would, before the rest of
// the table is read (which test runs decides what the table may vary).
const lab::LabTestInfo* chosen_test(const toml::table& lab_table, const std::string& lab_name) {
  const params::ParamSpec spec = lab_test_param();
  std::string name = std::get<std::string>(*spec.value);
  if (const toml::node* n = lab_table.get("test"))
    name = std::get<std::string>(
        params::parse_value(*n, spec, params::ParseContext{.dimension = 3, .label = "[" + lab_name + "]"}));
  return lab::find_lab_test(name);
}
}  // namespace

nlohmann::json StudyInput::journal_header() const {
  return {{"study", lab_name}, {"input", text}, {"overrides", overrides}};
}

toml::table StudyInput::lab_table() const {
  toml::table root = parse_scenario_toml(text, source_name);
  apply_overrides(root, lab_overrides);
  toml::node* n = root.get(lab_name);
  if (!n) return {};
  if (!n->is_table())
    throw InputError(params::location_of(n->source()),
                     fmt::format("'{}' must be a table ([{}])", lab_name, lab_name));
  return std::move(*n->as_table());
}

StudyInput read_study_input(const std::optional<fs::path>& file, const std::vector<std::string>& overrides,
                            const std::string& lab_name) {
  StudyInput in;
  in.file = file;
  in.lab_name = lab_name;
  in.overrides = overrides;
  const std::string prefix = lab_name + ".";
  for (const std::string& o : overrides)
    (o.rfind(prefix, 0) == 0 ? in.lab_overrides : in.test_overrides).push_back(o);
  if (file) {
    in.text = read_input_file(*file, InputKind::Scenario, fmt::format("{} file", lab_name));
    in.source_name = file->string();
  }
  // Without a file the lab table is what --set gives, on an empty document,
  // and the test's built-in input is the base.
  in.test = chosen_test(in.lab_table(), lab_name);
  if (!file) {
    in.text = in.test->default_input();
    in.source_name = in.test->default_name;
  }
  // The base test must be valid on its own, before anything is varied.
  (void)in.load_test({});
  return in;
}

}  // namespace mpsoil::trials
