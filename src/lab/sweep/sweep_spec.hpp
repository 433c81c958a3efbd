#pragma once
// A parameter study (`mpsoil sweep`): the [sweep] table of a lab test's file
// (a UCT file by default) says which values to vary over lists or ranges;
// every combination (grid) or the lists side by side (zip) is one trial of
// the file's test.
#include <toml++/toml.h>

#include <string>
#include <vector>

#include "lab/trials/study_input.hpp"
#include "lab/uct/measured_curve.hpp"
#include "params/param_spec.hpp"

namespace mpsoil::sweep {

struct SweepAxis {
  std::string key;                  // as written: "density", "solver.scheme"
  std::string path;                 // for --set: "uct.density" (a key of the test's section), "solver.scheme"
  std::vector<std::string> values;  // value texts, in order
};

struct MeasuredCurve {
  std::string label;
  std::string file;
  uct::Curve curve;
};

struct SweepSpec {
  std::string title;
  bool grid = true;
  std::vector<SweepAxis> axes;  // in file order
  std::vector<MeasuredCurve> measured;
  // The trials, each one value per axis (same order as axes).
  std::vector<std::vector<trials::Setting>> points;
};

const params::Schema& sweep_schema();

// One `key = [values]` or `key = { from, to, count, scale }` entry of a
// vary table (also used by [calibrate.for_each]); `table` names it in
// messages. A key without a dot is one of the test's section.
SweepAxis read_sweep_axis(const std::string& key, const toml::node& node, const std::string& table,
                          const lab::LabTestInfo& test);

// Reads and checks [sweep] (file:line errors), and checks that every point
// makes a valid test before anything runs.
SweepSpec read_sweep_spec(const trials::StudyInput& input);

}  // namespace mpsoil::sweep
