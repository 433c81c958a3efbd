#pragma once
// A laboratory test: a component, chosen by name, in the style of the
// material models (models/material_model.hpp) and the solver schemes
// (solver/scheme.hpp). A test has its own command (`mpsoil uct`) and input
// section ([uct]), builds its scenario from that section, measures, and
// reports named scalar results (summary.json) and a curve (a CSV). Sweeps
// and calibrations (lab/sweep/, lab/calibration/) drive any registered test
// by name through this declaration, each trial a process of the test's
// command (lab/trials/). docs/ARCHITECTURE.md lists the files a new test
// adds.
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "params/param_spec.hpp"
#include "scenario/scenario.hpp"

namespace mpsoil::lab {

// A named scalar result, as the test's summary.json holds it (SI units).
struct ResultSpec {
  std::string key;                // in summary.json and a study's journal, e.g. "qu_Pa"
  std::string label;              // in tables, e.g. "q_u"
  std::string unit;               // shown in tables, e.g. "kPa"
  double unit_scale = 1.0;        // SI value x unit_scale = shown value
  std::string format = "{:.4g}";  // of the shown value, for fmt
  std::string doc;
};

// The curve a test writes: a CSV in the run folder, its x and y columns
// found by the start of their header ("strain [", "stress [": a CSV may
// gain columns; values in SI), with their labels and units for plots.
struct CurveSpec {
  std::string file;
  std::string x_column, y_column;
  std::string x_label, y_label;         // "axial strain"
  std::string x_unit, y_unit;           // shown, e.g. "%"
  double x_scale = 1.0, y_scale = 1.0;  // SI value x scale = shown value
};

// What a study needs of a loaded test: the scenario it runs and the
// material it tests.
struct LabCase {
  Scenario scenario;
  std::string material;  // the tested material, by name in scenario.materials
};

// The tested material of a case, or null when the scenario has none of that name.
inline const MaterialSpec* tested_material(const LabCase& c) {
  for (const MaterialSpec& m : c.scenario.materials)
    if (m.name == c.material) return &m;
  return nullptr;
}

// One point of a sweep, as a test's own analysis of the sweep sees it.
struct StudyPoint {
  std::vector<std::pair<std::string, std::string>> settings;  // (--set path, value text) of the point
  std::string status;                                         // the trial's status ("completed", ...)
  std::map<std::string, double> results;                      // by ResultSpec key, SI
  LabCase test;                                               // the point's test, as loaded
};

// What a test reads from a sweep beyond the table of results (the UCT: the
// rate dependence of a sweep over strain rates): a section of results.md and
// files beside it (name, content).
struct SweepAnalysis {
  std::string markdown;
  std::vector<std::pair<std::string, std::string>> files;
};

struct LabTestInfo {
  std::string name;   // the command and the input section
  std::string title;  // in messages: "UCT"
  std::string doc;
  const params::Schema& (*schema)();  // its input section
  std::vector<ResultSpec> results;
  CurveSpec curve;
  // The built-in input (the test of the paper) when a study names no file,
  // and the name it goes by.
  const char* (*default_input)();
  std::string default_name;
  // The test's input text with --set values, checked as the test's command
  // would check it (InputError); a study checks every trial so before it
  // starts the trial's process.
  LabCase (*load)(std::string_view text, const std::string& source_name,
                  const std::vector<std::string>& overrides);

  // The test's analysis of a sweep (nullptr, or nullopt from it: none for
  // this sweep).
  std::optional<SweepAnalysis> (*analyse_sweep)(std::span<const StudyPoint> points) = nullptr;

  const ResultSpec* find_result(std::string_view key) const;
};

// Tables of a test's file that belong to the studies built on the test
// (calibration, sweeps); the test itself ignores them.
inline constexpr const char* kStudyTables[] = {"calibrate", "sweep"};

// Every test compiled in; the order is the order of the docs.
std::span<const LabTestInfo> lab_tests();
const LabTestInfo* find_lab_test(std::string_view name);
std::vector<std::string> lab_test_names();

}  // namespace mpsoil::lab
