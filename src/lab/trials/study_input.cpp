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

uct::UctCase StudyInput::load_test(const std::vector<Setting>& settings) const {
  std::vector<std::string> all = test_overrides;
  for (const Setting& s : settings) all.push_back(s.path + "=" + s.value);
  return uct::load_uct_text(text, source_name, all);
}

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
  if (file) {
    in.text = read_input_file(*file, InputKind::Scenario, fmt::format("{} file", lab_name));
    in.source_name = file->string();
  } else {
    in.text = uct::default_uct_toml();
    in.source_name = "uct_paper_3mm";
  }
  const std::string prefix = lab_name + ".";
  for (const std::string& o : overrides)
    (o.rfind(prefix, 0) == 0 ? in.lab_overrides : in.test_overrides).push_back(o);
  (void)in.lab_table();
  // The base test must be valid on its own, before anything is varied.
  (void)in.load_test({});
  return in;
}

}  // namespace mpsoil::trials
