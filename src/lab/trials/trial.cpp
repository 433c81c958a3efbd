#include "lab/trials/trial.hpp"

#include <fstream>
#include <set>
#include <sstream>

namespace mpsoil::trials {

std::string TrialRequest::key() const {
  std::string k;
  for (const Setting& s : settings) {
    if (!k.empty()) k += ';';
    k += s.path + '=' + s.value;
  }
  return k;
}

namespace {
// The keys of a trial's record that are not results.
const std::set<std::string> kRecordKeys = {"trial",   "settings",  "status",  "wall_time_s",
                                           "threads", "exit_code", "message", "out_dir"};
}  // namespace

std::optional<double> TrialResult::result(const std::string& key) const {
  const auto it = results.find(key);
  if (it == results.end()) return std::nullopt;
  return it->second;
}

nlohmann::json to_json(const TrialResult& r) {
  nlohmann::json settings = nlohmann::json::array();
  for (const Setting& s : r.request.settings) settings.push_back({s.path, s.value});
  nlohmann::json j = {{"trial", r.index},     {"settings", settings},
                      {"status", r.status},   {"wall_time_s", r.wall_seconds},
                      {"threads", r.threads}, {"exit_code", r.exit_code},
                      {"message", r.message}, {"out_dir", r.out_dir}};
  // The results beside them, by their keys, as the test's summary.json has them.
  for (const auto& [key, value] : r.results) j[key] = value;
  return j;
}

TrialResult trial_from_json(const nlohmann::json& j) {
  TrialResult r;
  r.index = j.at("trial").get<int>();
  for (const auto& s : j.at("settings"))
    r.request.settings.push_back(Setting{s.at(0).get<std::string>(), s.at(1).get<std::string>()});
  r.status = j.at("status").get<std::string>();
  // Every other number is a result (null: one the trial did not give, as
  // journals of earlier versions wrote them).
  for (const auto& [key, value] : j.items())
    if (!kRecordKeys.count(key) && value.is_number()) r.results[key] = value.get<double>();
  r.wall_seconds = j.at("wall_time_s").get<double>();
  r.threads = j.value("threads", 0);
  r.exit_code = j.value("exit_code", 0);
  r.message = j.value("message", "");
  r.out_dir = j.value("out_dir", "");
  return r;
}

uct::Curve read_trial_curve(const std::filesystem::path& trial_dir, const lab::CurveSpec& spec) {
  std::ifstream in(trial_dir / spec.file);
  uct::Curve curve;
  std::string line;
  if (!in || !std::getline(in, line)) return curve;
  // Find the columns by name: the CSV may gain columns.
  int strain_col = -1, stress_col = -1, col = 0;
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ','); ++col) {
    if (name.rfind(spec.x_column, 0) == 0) strain_col = col;
    if (name.rfind(spec.y_column, 0) == 0) stress_col = col;
  }
  if (strain_col < 0 || stress_col < 0) return curve;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    double strain = 0, stress = 0;
    int found = 0;
    col = 0;
    for (std::string cell; std::getline(row, cell, ','); ++col) {
      if (col == strain_col) strain = std::stod(cell), ++found;
      if (col == stress_col) stress = std::stod(cell), ++found;
    }
    if (found == 2) curve.emplace_back(strain, stress);
  }
  return curve;
}

}  // namespace mpsoil::trials
