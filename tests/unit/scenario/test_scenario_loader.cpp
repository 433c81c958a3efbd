#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "scenario/frame_format_setting.hpp"
#include "scenario/loader.hpp"
#include "scenario/schema.hpp"

using namespace mpsoil;

namespace {

const char* kBase = R"([simulation]
dimension = 2
particle_spacing = "10 mm"
end_time = "2 s"

[materials.water]
preset = "water"

[[bodies]]
name = "column"
role = "fluid"
material = "water"
shape = "box"
min = [0.0, 0.0]
max = [0.2, "400 mm"]

[[bodies]]
name = "tank"
role = "fixed_wall"
material = "water"
shape = "box"
wall = "container"
open_faces = ["+y"]
min = [0.0, 0.0]
max = [0.8, 0.6]
)";

// The message of the InputError that loading `text` throws ("" if none).
std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    load_scenario_text(text, "case.toml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expect_contains(const std::string& msg, const std::string& part) {
  EXPECT_NE(msg.find(part), std::string::npos) << "message: " << msg << "\nexpected to contain: " << part;
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

}  // namespace

TEST(ScenarioLoader, ResolvesUnitsDefaultsAndPresets) {
  const Scenario sc = load_scenario_text(kBase, "case.toml");
  EXPECT_EQ(sc.dimension, 2);
  EXPECT_DOUBLE_EQ(sc.spacing, 0.01);
  EXPECT_DOUBLE_EQ(sc.end_time, 2.0);
  EXPECT_DOUBLE_EQ(sc.gravity[1], -9.81);  // default: down the last axis
  EXPECT_DOUBLE_EQ(sc.gravity[0], 0.0);
  EXPECT_DOUBLE_EQ(sc.radius_laplacian, 0.04);  // 2-D default 4.0 l0
  EXPECT_DOUBLE_EQ(sc.radius_number_density, 0.021);
  EXPECT_DOUBLE_EQ(sc.frame_interval, 2.0 / 50.0);
  ASSERT_EQ(sc.materials.size(), 1u);
  EXPECT_EQ(sc.materials[0].model, "newtonian");
  EXPECT_DOUBLE_EQ(sc.materials[0].density, 1000.0);
  EXPECT_DOUBLE_EQ(sc.materials[0].instance->viscosity(1.0), 1e-3);
  ASSERT_EQ(sc.bodies.size(), 2u);
  EXPECT_DOUBLE_EQ(sc.bodies[0].max[1], 0.4);
  EXPECT_EQ(sc.bodies[1].wall_form, WallForm::Container);
  EXPECT_EQ(sc.bodies[1].open_faces, 1u << 3);  // +y
  EXPECT_EQ(sc.bodies[1].wall_layers, 2);
  EXPECT_EQ(sc.bodies[1].dummy_layers, 2);  // floor(4.0) - 2
  const auto j = sc.resolved_json();
  EXPECT_DOUBLE_EQ(j["simulation"]["particle_spacing"].get<double>(), 0.01);
  EXPECT_EQ(j["bodies"][1]["name"], "tank");
}

TEST(ScenarioLoader, ThreeDimensionalDefaults) {
  std::string text = replace(kBase, "dimension = 2", "dimension = 3");
  text = replace(text, "min = [0.0, 0.0]\nmax = [0.2, \"400 mm\"]",
                 "min = [0.0, 0.0, 0.0]\nmax = [0.2, 0.2, 0.4]");
  text = replace(text, "open_faces = [\"+y\"]\nmin = [0.0, 0.0]\nmax = [0.8, 0.6]",
                 "open_faces = [\"+z\"]\nmin = [0.0, 0.0, 0.0]\nmax = [0.8, 0.2, 0.6]");
  const Scenario sc = load_scenario_text(text, "case.toml");
  EXPECT_DOUBLE_EQ(sc.gravity[2], -9.81);
  EXPECT_DOUBLE_EQ(sc.radius_laplacian, 0.031);
  EXPECT_EQ(sc.bodies[1].dummy_layers, 1);  // floor(3.1) - 2
}

TEST(ScenarioLoader, UnknownKeyNamesFileLineAndClosestKey) {
  const std::string msg = error_of(replace(kBase, "end_time", "end_tme"));
  expect_contains(msg, "case.toml:4:");
  expect_contains(msg, "unknown key 'end_tme'");
  expect_contains(msg, "did you mean 'end_time'");
}

TEST(ScenarioLoader, UnknownSectionIsAnError) {
  const std::string msg = error_of(std::string(kBase) + "\n[outptu]\nframe_interval = 1\n");
  expect_contains(msg, "unknown section 'outptu'");
  expect_contains(msg, "did you mean 'output'");
}

TEST(ScenarioLoader, FrameFormatDefaultsAndChoices) {
  const FrameFormat def = read_frame_format(load_scenario_text(kBase, "case.toml").sections);
  EXPECT_EQ(def.precision, FrameFormat::Precision::Float32);
  EXPECT_EQ(def.compression, FrameFormat::Compression::Zlib);
  EXPECT_EQ(def.level, 1);
  const FrameFormat exact = read_frame_format(
      load_scenario_text(std::string(kBase) + "\n[output]\nprecision = \"float64\"\ncompression = \"none\"\n",
                         "case.toml")
          .sections);
  EXPECT_EQ(exact.precision, FrameFormat::Precision::Float64);
  EXPECT_EQ(exact.compression, FrameFormat::Compression::None);
  const FrameFormat six =
      read_frame_format(load_scenario_text(kBase, "case.toml", {"output.compression_level=6"}).sections);
  EXPECT_EQ(six.level, 6);
  EXPECT_EQ(six.compression, FrameFormat::Compression::Zlib);

  // A wrong value names the file, the line, the key and what is allowed.
  std::string msg = error_of(std::string(kBase) + "\n[output]\ncompression = \"gzip\"\n");
  expect_contains(msg, "case.toml:28:");
  expect_contains(msg, "[output] compression: \"gzip\" is not allowed");
  expect_contains(msg, "allowed: \"zlib\", \"none\"");
  msg = error_of(std::string(kBase) + "\n[output]\nprecision = \"double\"\n");
  expect_contains(msg, "[output] precision");
  expect_contains(msg, "allowed: \"float32\", \"float64\"");
  msg = error_of(std::string(kBase) + "\n[output]\ncompression_level = 0\n");
  expect_contains(msg, "[output] compression_level: 0 is out of range; allowed: [1, 9]");
}

TEST(ScenarioLoader, KeyOfAnotherShapeIsExplained) {
  const std::string msg = error_of(replace(kBase, "min = [0.0, 0.0]\nmax = [0.2, \"400 mm\"]",
                                           "radius = 0.1\nmin = [0.0, 0.0]\nmax = [0.2, 0.4]"));
  expect_contains(msg, "'radius' is a key of shape 'cylinder'");
  expect_contains(msg, "body 'column'");
}

TEST(ScenarioLoader, WrongTypeNamesKeyValueAndExpectation) {
  const std::string msg = error_of(replace(kBase, "end_time = \"2 s\"", "end_time = true"));
  expect_contains(msg, "case.toml:4:");
  expect_contains(msg, "end_time");
  expect_contains(msg, "boolean true");
  expect_contains(msg, "time (s)");
}

TEST(ScenarioLoader, OutOfRangeNamesTheAllowedRange) {
  std::string msg = error_of(replace(kBase, "end_time = \"2 s\"", "end_time = \"-2 s\""));
  expect_contains(msg, "out of range");
  expect_contains(msg, "> 0 s");
  msg = error_of(replace(kBase, "dimension = 2", "dimension = 4"));
  expect_contains(msg, "dimension");
  expect_contains(msg, "[2, 3]");
  msg = error_of(std::string(kBase) + "\n[mps]\nradius_laplacian = 1.5\n");
  expect_contains(msg, "radius_laplacian");
  expect_contains(msg, "[2, 5]");
}

// A step range that cannot hold a step: the message names the file, the
// line of the key at fault and both bounds.
TEST(ScenarioLoader, TimeStepBoundsThatCannotHoldAStepAreRefused) {
  std::string msg = error_of(std::string(kBase) + "\n[time_step]\ndt_max = \"1 ms\"\ndt_min = \"2 ms\"\n");
  expect_contains(msg, "case.toml:29:");
  expect_contains(msg, "dt_min = 0.002 s must not exceed dt_max = 0.001 s");
  // dt_min left at its default: the dt_max given is at fault.
  msg = error_of(std::string(kBase) + "\n[time_step]\ndt_max = \"0 s\"\n");
  expect_contains(msg, "dt_max");
  msg = error_of(std::string(kBase) + "\n[time_step]\ndt_max = \"1 ms\"\ndt_initial = \"5 ms\"\n");
  expect_contains(msg, "case.toml:29:");
  expect_contains(msg, "dt_initial = 0.005 s lies outside [dt_min, dt_max]");
}

TEST(ScenarioLoader, WrongUnitIsRejected) {
  const std::string msg = error_of(replace(kBase, "\"10 mm\"", "\"10 kPa\""));
  expect_contains(msg, "particle_spacing");
  expect_contains(msg, "pressure");
  expect_contains(msg, "length");
}

TEST(ScenarioLoader, VectorNeedsOneComponentPerDimension) {
  const std::string msg = error_of(replace(kBase, "max = [0.2, \"400 mm\"]", "max = [0.2, 0.4, 0.1]"));
  expect_contains(msg, "expected 2 components");
}

TEST(ScenarioLoader, MissingRequiredKeyAndUnknownMaterial) {
  expect_contains(error_of(replace(kBase, "end_time = \"2 s\"\n", "")), "required key 'end_time' is missing");
  expect_contains(error_of(replace(kBase, "material = \"water\"\nshape = \"box\"\nmin",
                                   "material = \"watr\"\nshape = \"box\"\nmin")),
                  "material 'watr' is not defined (did you mean 'water'?)");
  expect_contains(error_of(replace(kBase, "preset = \"water\"", "model = \"newtonian\"")),
                  "'density' is missing");
}

TEST(ScenarioLoader, BadChoiceSuggestsTheClosest) {
  const std::string msg = error_of(replace(kBase, "role = \"fluid\"", "role = \"fluidd\""));
  expect_contains(msg, "\"fluidd\" is not allowed (did you mean 'fluid'?)");
  expect_contains(msg, "fixed_wall");
}

TEST(ScenarioLoader, GeometryAndRoleConsistency) {
  expect_contains(error_of(replace(kBase, "max = [0.2, \"400 mm\"]", "max = [-0.2, 0.4]")),
                  "max must exceed min");
  expect_contains(error_of(replace(kBase, "role = \"fixed_wall\"", "role = \"fluid\"")),
                  "applies to walls only");
  expect_contains(error_of(replace(kBase, "name = \"tank\"", "name = \"column\"")), "used twice");
  expect_contains(error_of(replace(kBase, "open_faces = [\"+y\"]", "open_faces = [\"+z\"]")),
                  "does not exist in a 2-D");
}

TEST(ScenarioLoader, InvalidTomlReportsLine) {
  const std::string msg = error_of("[simulation]\ndimension = = 2\n");
  expect_contains(msg, "case.toml:2");
  expect_contains(msg, "invalid TOML");
}

TEST(ScenarioLoader, OverridesGoThroughTheSameChecks) {
  const Scenario sc = load_scenario_text(kBase, "case.toml",
                                         {"simulation.end_time=5 s", "materials.water.viscosity=2e-3",
                                          "bodies.column.max=[0.3, 0.5]", "mps.radius_laplacian=3.1"});
  EXPECT_DOUBLE_EQ(sc.end_time, 5.0);
  EXPECT_DOUBLE_EQ(sc.materials[0].instance->viscosity(0.0), 2e-3);
  EXPECT_DOUBLE_EQ(sc.bodies[0].max[0], 0.3);
  EXPECT_DOUBLE_EQ(sc.radius_laplacian, 0.031);

  expect_contains(error_of(kBase, {"simulation.end_tim=5"}), "did you mean 'end_time'");
  expect_contains(error_of(kBase, {"simulation.end_time=-5"}), "--set simulation.end_time=-5");
  expect_contains(error_of(kBase, {"bodies.colum.max=[1,1]"}),
                  "no body named 'colum' (did you mean 'column'?)");
  expect_contains(error_of(kBase, {"end_time"}), "expected path=value");
}

TEST(ScenarioLoader, EverySectionIsDeclaredAndDocumented) {
  // The docs list section_schemas(); a section the loader accepts but that
  // has no declaration there would be undocumented.
  std::vector<std::string> declared;
  for (const auto* s : scenario_schema::section_schemas()) declared.push_back(s->name);
  for (const auto& name : scenario_schema::top_level_sections()) {
    // The arrays of tables have schemas of their own.
    if (name == "materials" || name == "bodies" || name == "inlets" || name == "outlets" || name == "probes")
      continue;
    EXPECT_NE(std::find(declared.begin(), declared.end(), name), declared.end()) << name;
  }
  EXPECT_EQ(declared.size() + 5, scenario_schema::top_level_sections().size());
  EXPECT_EQ(scenario_schema::inlet().name, "inlets");
  EXPECT_EQ(scenario_schema::probe().name, "probes");
  EXPECT_EQ(scenario_schema::outlet().name, "outlets");
}

TEST(ScenarioLoader, FluidUnderGravityNeedsAWall) {
  const std::string no_tank =
      std::string(kBase).substr(0, std::string(kBase).find("[[bodies]]\nname = \"tank\""));
  expect_contains(error_of(no_tank), "no wall holds them");
  // Without gravity a free body of fluid is fine.
  EXPECT_EQ(error_of(no_tank, {"simulation.gravity=[0, 0]"}), "");
}

namespace {
// kBase with a nozzle above the column and a drain at the tank's right end.
std::string with_flow(const std::string& inlet_extra = "", const std::string& outlet_extra = "") {
  return std::string(kBase) + R"(
[[inlets]]
name = "nozzle"
material = "water"
center = [0.4, 0.5]
direction = [0, -1]
diameter = "30 mm"
speed = "0.5 m/s"
)" + inlet_extra +
         R"(
[[outlets]]
name = "drain"
min = [0.7, 0.0]
max = [0.8, 0.1]
)" + outlet_extra;
}
}  // namespace

// A period shorter than twice the Laplacian radius (4 l0 in 2-D) would let a
// particle see two images of one neighbour: refused at load, not left to the
// neighbour search's internal check.
TEST(ScenarioLoader, PeriodShorterThanTwiceTheSearchRadiusIsRefused) {
  const std::string periodic_x = kBase + std::string(
                                             "\n[domain]\nmin = [0.0, -0.1]\nmax = [0.06, 0.8]\n"
                                             "periodic = [\"x\"]\n");
  const std::string msg = error_of(periodic_x);
  expect_contains(msg, "case.toml");
  expect_contains(msg, "period along x (max - min = 0.06 m, 6 l0)");
  expect_contains(msg, "at least 0.08 m");
  EXPECT_EQ(error_of(replace(periodic_x, "max = [0.06, 0.8]", "max = [0.08, 0.8]")), "");
}

TEST(ScenarioLoader, InletsAndOutletsAreRead) {
  const Scenario sc =
      load_scenario_text(with_flow("start_time = \"0.1 s\"\nbuffer_length = 3\n"), "case.toml");
  ASSERT_EQ(sc.inlets.size(), 1u);
  ASSERT_EQ(sc.outlets.size(), 1u);
  const InletSpec& in = sc.inlets[0];
  EXPECT_EQ(in.name, "nozzle");
  EXPECT_EQ(in.material, 0u);
  EXPECT_DOUBLE_EQ(in.direction[1], -1.0);
  EXPECT_DOUBLE_EQ(in.diameter, 0.03);
  EXPECT_DOUBLE_EQ(in.speed, 0.5);
  EXPECT_DOUBLE_EQ(in.start_time, 0.1);
  EXPECT_TRUE(std::isinf(in.end_time));
  EXPECT_DOUBLE_EQ(in.buffer_length, 0.03);
  EXPECT_DOUBLE_EQ(sc.outlets[0].max[0], 0.8);
  // The direction is normalised; the buffer defaults to the largest radius.
  const Scenario d = load_scenario_text(with_flow(), "case.toml", {"inlets.nozzle.direction=[3, -4]"});
  EXPECT_DOUBLE_EQ(d.inlets[0].direction[0], 0.6);
  EXPECT_DOUBLE_EQ(d.inlets[0].direction[1], -0.8);
  EXPECT_DOUBLE_EQ(d.inlets[0].buffer_length, d.radius_laplacian);
  EXPECT_TRUE(d.resolved_json().contains("inlets"));
  EXPECT_FALSE(load_scenario_text(kBase, "case.toml").resolved_json().contains("inlets"))
      << "a scenario without inlets keeps its fingerprint";
}

TEST(ScenarioLoader, BadInletsAndOutletsAreRefusedWithReasons) {
  // Line of the inlet's keys in with_flow(): kBase has 30 lines.
  std::string msg =
      error_of(replace(with_flow(), "material = \"water\"\ncenter", "material = \"watr\"\ncenter"));
  expect_contains(msg, "case.toml:");
  expect_contains(msg, "inlet 'nozzle': material 'watr' is not defined (did you mean 'water'?)");
  msg = error_of(with_flow(), {"inlets.nozzle.center=[0.4, 5.0]"});
  expect_contains(msg, "inlet 'nozzle': the nozzle");
  expect_contains(msg, "outside the domain");
  msg = error_of(with_flow(), {"inlets.nozzle.diameter=5mm"});
  expect_contains(msg, "diameter = 0.005 m is smaller than particle_spacing = 0.01 m");
  msg = error_of(with_flow(), {"inlets.nozzle.speed=0"});
  expect_contains(msg, "speed");
  expect_contains(msg, "> 0");
  msg = error_of(with_flow(), {"inlets.nozzle.speed=-1"});
  expect_contains(msg, "speed");
  msg = error_of(with_flow(), {"inlets.nozzle.direction=[0, 0]"});
  expect_contains(msg, "direction [0, 0] has no length");
  msg = error_of(with_flow("start_time = 2\nend_time = 1\n"));
  expect_contains(msg, "end_time = 1 s must come after start_time = 2 s");
  msg = error_of(with_flow("spede = 1\n"));
  expect_contains(msg, "unknown key 'spede' in inlet 'nozzle' (did you mean 'speed'?)");
  msg = error_of(with_flow(), {"outlets.drain.max=[0.7, 0.1]"});
  expect_contains(msg, "outlet 'drain': the box is empty");
  msg = error_of(with_flow(), {"outlets.drain.min=[7, 0]", "outlets.drain.max=[8, 1]"});
  expect_contains(msg, "outlet 'drain': the box [7, 0] .. [8, 1] m lies outside the domain");
  // Both schemes take inlets and outlets.
  EXPECT_EQ(load_scenario_text(with_flow(), "flow.toml", {"solver.scheme=consistent"}).inlets.size(), 1u);
  msg = error_of(with_flow() + "\n[[outlets]]\nname = \"drain\"\nmin = [0, 0]\nmax = [1, 1]\n");
  expect_contains(msg, "outlet name 'drain' is used twice");
  msg = error_of(with_flow("speed_table = [[0, 0], [1, 1]]\n"));
  expect_contains(msg, "inlet 'nozzle': give either 'speed' (constant) or 'speed_table'");
  expect_contains(msg, "not both");
  msg = error_of(replace(with_flow(), "speed = \"0.5 m/s\"", "speed_table = [[0, \"1 m/s\"], [1, -1]]"));
  expect_contains(msg, "speed_table (row 2)");
  expect_contains(msg, "out of range");
  msg = error_of(replace(with_flow(), "speed = \"0.5 m/s\"", "speed_table = [[0, 1, 2]]"));
  expect_contains(msg, "expected a row of 2 numbers [t, v]");
  msg = error_of(replace(with_flow(), "speed = \"0.5 m/s\"\n", ""));
  expect_contains(msg, "give either 'speed' (constant) or 'speed_table'");
  expect_contains(error_of(with_flow(), {"inlets.nozle.speed=1"}),
                  "no inlet named 'nozle' (did you mean 'nozzle'?)");
  expect_contains(error_of("inlets = 3\n" + std::string(kBase)), "'inlets' must be an array of tables");
}
