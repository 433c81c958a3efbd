#pragma once
// The input of a study (a calibration or a sweep): a UCT file with one more
// table ([calibrate] or [sweep]) and the --set values of the command line.
// The UCT part is the base test of every trial; the lab table says what to
// vary. Both are checked here, before any trial runs.
#include <toml++/toml.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lab/trials/trial.hpp"
#include "lab/uct/uct_spec.hpp"

namespace mpsoil::trials {

struct StudyInput {
  std::optional<std::filesystem::path> file;  // none: the built-in paper UCT
  std::string text;                           // the file's text
  std::string source_name;
  std::vector<std::string> overrides;       // every --set, as given
  std::vector<std::string> test_overrides;  // the --set values for the test (not for the lab table)
  std::vector<std::string> lab_overrides;   // the --set values for the lab table
  std::string lab_name;                     // "calibrate" or "sweep"

  // The lab table with its --set values (empty if absent), parsed afresh:
  // toml++ keeps a node's file:line only when it is moved, not copied, so
  // each reader gets its own table to take apart.
  toml::table lab_table() const;

  // A path of the file, relative to the file's folder.
  std::filesystem::path resolve(const std::filesystem::path& p) const;
  // The base test with `settings` on top; InputError if they do not make a
  // valid UCT (checked before a trial is started).
  uct::UctCase load_test(const std::vector<Setting>& settings) const;
  // What a journal must match to be resumed: the study kind and its input.
  nlohmann::json journal_header() const;
};

StudyInput read_study_input(const std::optional<std::filesystem::path>& file,
                            const std::vector<std::string>& overrides, const std::string& lab_name);

// A real value for a --set: shortest text that reads back to the same double.
std::string exact_text(double value);

}  // namespace mpsoil::trials
