#pragma once
// The journal of a study (calibration or sweep): one JSON line per finished
// trial, appended and flushed to the disk as the trial finishes, so a study
// that is killed loses at most the trials that were running. Its first line
// describes the study (the input it was started from); `--resume` accepts
// the journal only for the same input and reuses every trial in it.
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lab/trials/trial.hpp"

namespace mpsoil::trials {

class Journal {
 public:
  // Starts a new journal at `path` (refusing to replace one that holds
  // trials unless `force`), or with `resume` reads the existing one and
  // checks that its header equals `header` (InputError listing what
  // differs). A last line cut short by a kill is dropped with a warning.
  Journal(std::filesystem::path path, nlohmann::json header, bool resume, bool force);

  const std::filesystem::path& path() const { return path_; }
  const std::vector<TrialResult>& trials() const { return trials_; }
  // The finished trial with this request key, or nullptr.
  const TrialResult* find(const std::string& key) const;
  // Appends one trial durably (write + fsync); throws RuntimeFailure.
  void append(const TrialResult& r);

 private:
  std::filesystem::path path_;
  std::vector<TrialResult> trials_;
  std::map<std::string, std::size_t> by_key_;
};

}  // namespace mpsoil::trials
