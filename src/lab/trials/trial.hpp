#pragma once
// One trial of a calibration or a sweep: the UCT of a base file with some
// values set, run as its own `mpsoil uct` process (so a trial that crashes,
// hangs or is killed never takes the study with it), and what it gave.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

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
  std::string status;                           // completed, stopped-after-peak, collapsed, failed, rejected
  std::optional<double> qu, strain_at_qu, e50;  // [Pa], [-], [Pa]
  double wall_seconds = 0.0;
  int threads = 0;  // OpenMP threads of the trial process
  int exit_code = 0;
  std::string message;  // why it collapsed, failed or was rejected
  std::string out_dir;  // the trial's folder, relative to the study folder

  bool collapsed() const { return status == "collapsed"; }
  // A strength the search may use: the test ran and carried load.
  bool has_strength() const { return qu.has_value() && status != "collapsed" && status != "failed"; }
};

nlohmann::json to_json(const TrialResult& r);
// Throws std::exception on a malformed record (the journal reader decides).
TrialResult trial_from_json(const nlohmann::json& j);

// The (strain, area-corrected stress) curve of a finished trial, from its
// uct.csv; empty when there is none.
uct::Curve read_trial_curve(const std::filesystem::path& trial_dir);

}  // namespace mpsoil::trials
