#pragma once
// One trial of a calibration or a sweep: the lab test of a base file
// (lab/lab_test.hpp) with some values set, run as its own process of the
// test's command, e.g. `mpsoil uct` (so a trial that crashes, hangs or is
// killed never takes the study with it), and what it gave.
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lab/lab_test.hpp"
#include "lab/uct/measured_curve.hpp"

namespace mpsoil::trials {

// One value of a trial, as `--set path=value` takes it.
struct Setting {
  std::string path;   // e.g. "uct.plastic_viscosity"
  std::string value;  // e.g. "18850.25" (SI) or "1172 kg/m^3"
  bool operator==(const Setting&) const = default;
};

struct TrialRequest {
  std::vector<Setting> settings;
  // Identity in a journal: the settings in order, "path=value;...". Two
  // requests with the same key are the same simulation.
  std::string key() const;
};

struct TrialResult {
  int index = 0;  // 1-based, in the order the study asked for trials
  TrialRequest request;
  std::string status;  // completed, stopped-after-peak, collapsed, failed, rejected
  // The test's named results that the trial gave (SI), by their keys
  // (lab::ResultSpec): q_u, eps_f and E50 of a UCT.
  std::map<std::string, double> results;
  double wall_seconds = 0.0;
  int threads = 0;  // OpenMP threads of the trial process
  int exit_code = 0;
  std::string message;  // why it collapsed, failed or was rejected
  std::string out_dir;  // the trial's folder, relative to the study folder

  bool collapsed() const { return status == "collapsed"; }
  std::optional<double> result(const std::string& key) const;
  // A result the search may use: the test ran, carried load and gave it.
  bool has_result(const std::string& key) const {
    return results.count(key) != 0 && status != "collapsed" && status != "failed";
  }
};

nlohmann::json to_json(const TrialResult& r);
// Throws std::exception on a malformed record (the journal reader decides).
TrialResult trial_from_json(const nlohmann::json& j);

// The curve of a finished trial, from its CSV (a UCT's strain and
// area-corrected stress in uct.csv); empty when there is none.
uct::Curve read_trial_curve(const std::filesystem::path& trial_dir, const lab::CurveSpec& curve);

}  // namespace mpsoil::trials
