#pragma once
// The input of a study (a calibration or a sweep): the input file of a lab
// test (lab/lab_test.hpp; a UCT file by default) with one more table
// ([calibrate] or [sweep]) and the --set values of the command line. The
// test's part is the base test of every trial; the lab table says what to
// vary and, by its key `test`, which test runs. Both are checked here,
// before any trial runs.
#include <toml++/toml.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lab/lab_test.hpp"
#include "lab/trials/trial.hpp"

namespace mpsoil::trials {

struct StudyInput {
  std::optional<std::filesystem::path> file;  // none: the test's built-in input (the paper's UCT)
  std::string text;                           // the file's text
  std::string source_name;
  std::vector<std::string> overrides;       // every --set, as given
  std::vector<std::string> test_overrides;  // the --set values for the test (not for the lab table)
  std::vector<std::string> lab_overrides;   // the --set values for the lab table
  std::string lab_name;                     // "calibrate" or "sweep"
  const lab::LabTestInfo* test = nullptr;   // the lab table's `test` (default "uct")

  // The lab table with its --set values (empty if absent), parsed afresh:
  // toml++ keeps a node's file:line only when it is moved, not copied, so
  // each reader gets its own table to take apart.
  toml::table lab_table() const;

  // A path of the file, relative to the file's folder.
  std::filesystem::path resolve(const std::filesystem::path& p) const;
  // The base test with `settings` on top; InputError if they do not make a
  // valid test (checked before a trial is started).
  lab::LabCase load_test(const std::vector<Setting>& settings) const;
  // What a journal must match to be resumed: the study kind and its input.
  nlohmann::json journal_header() const;
};

StudyInput read_study_input(const std::optional<std::filesystem::path>& file,
                            const std::vector<std::string>& overrides, const std::string& lab_name);

// The `test` key of a lab table, declared once for [calibrate] and [sweep].
params::ParamSpec lab_test_param();

// A real value for a --set: shortest text that reads back to the same double.
std::string exact_text(double value);

}  // namespace mpsoil::trials
