// The material library (materials/*.toml, built into the program): every
// entry is a valid material file with its source, a scenario takes it by
// name with the file's values (and its lines for `mpsoil check`), and a copy
// of the file works with `from`.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "core/error.hpp"
#include "lab/uct/uct_spec.hpp"
#include "scenario/loader.hpp"
#include "scenario/material_library.hpp"
#include "temp_dir.hpp"

using namespace mpsoil;

namespace {

std::string scenario_with(const std::string& material_table) {
  return R"([simulation]
dimension = 2
particle_spacing = "20 mm"
end_time = "0.02 s"
gravity = [0, 0]

[solver]
scheme = "consistent"        # every model runs under it (the elastic soils only under it)

[materials.m]
)" + material_table +
         R"(

[[bodies]]
name = "heap"
role = "fluid"
material = "m"
shape = "box"
min = [0.0, 0.0]
max = [0.2, 0.2]
)";
}

double file_value(const LibraryMaterial& lib, const char* key) {
  return lib.file.material.get(key)->value<double>().value();
}

TEST(MaterialLibrary, HoldsTheFiveMaterialsEachWithItsSource) {
  for (const char* name : {"water", "ground", "soft_clay", "mud", "grout"})
    EXPECT_NE(find_library_material(name), nullptr) << name;
  for (const LibraryMaterial& m : material_library()) {
    EXPECT_FALSE(m.file.summary.empty()) << m.name;
    EXPECT_FALSE(m.file.reference.empty()) << m.name;
    EXPECT_EQ(m.file.path, "materials/" + m.name + ".toml");
  }
}

TEST(MaterialLibrary, AScenarioTakesEveryEntryByNameWithTheFilesValues) {
  for (const LibraryMaterial& lib : material_library()) {
    const Scenario sc = load_scenario_text(scenario_with("preset = \"" + lib.name + "\""), "s.toml");
    const MaterialSpec& m = sc.materials.at(0);
    EXPECT_EQ(m.model, lib.file.material.get("model")->value<std::string>().value()) << lib.name;
    EXPECT_DOUBLE_EQ(m.density, file_value(lib, "density")) << lib.name;
    if (m.model == "bingham") {
      for (const char* key : {"yield_stress", "plastic_viscosity", "yield_parameter"})
        EXPECT_DOUBLE_EQ(m.model_params.real(key), file_value(lib, key)) << lib.name << " " << key;
    }
    if (m.model == "elasto_viscoplastic") {
      for (const char* key :
           {"shear_modulus", "yield_stress", "plastic_viscosity", "remoulded_ratio", "softening_strain"})
        EXPECT_DOUBLE_EQ(m.model_params.real(key), file_value(lib, key)) << lib.name << " " << key;
    }
    // Where each value came from: the library file and its line.
    EXPECT_EQ(m.model_params.where("density").file, lib.file.path) << lib.name;
    EXPECT_GT(m.model_params.where("density").line, 0) << lib.name;
  }
  // The table's own keys override the library's.
  const Scenario over =
      load_scenario_text(scenario_with("preset = \"mud\"\nyield_stress = \"250 Pa\""), "o.toml");
  EXPECT_DOUBLE_EQ(over.materials[0].model_params.real("yield_stress"), 250.0);
  EXPECT_DOUBLE_EQ(over.materials[0].model_params.real("plastic_viscosity"), 10.0);
  // A UCT of a library soil.
  const uct::UctCase c = uct::load_uct_text("[uct]\nmaterial = \"soft_clay\"\n", "u.toml", {});
  EXPECT_DOUBLE_EQ(c.scenario.materials[c.scenario.bodies[0].material].model_params.real("yield_stress"),
                   5000.0);
}

TEST(MaterialLibrary, AnUnknownNameListsTheLibrary) {
  try {
    (void)load_scenario_text(scenario_with("preset = \"soft_cly\""), "s.toml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("soft_clay"), std::string::npos) << what;
    EXPECT_NE(what.find("grout"), std::string::npos) << what;
  }
}

TEST(MaterialLibrary, ACopyOfALibraryFileWorksWithFromAndItsSourceIsChecked) {
  mpsoil::testing::TempDir dir;
  const LibraryMaterial* grout = find_library_material("grout");
  ASSERT_NE(grout, nullptr);
  std::ofstream(dir / "my_grout.toml") << grout->text;
  std::ofstream(dir / "s.toml") << scenario_with("from = \"my_grout.toml\"\ndensity = 1480");
  const Scenario sc = load_scenario_file(dir / "s.toml");
  EXPECT_DOUBLE_EQ(sc.materials[0].density, 1480.0);
  EXPECT_DOUBLE_EQ(sc.materials[0].model_params.real("yield_stress"), 5.0);
  // [source] holds text under known keys only.
  std::ofstream(dir / "bad.toml")
      << "[source]\nsumary = \"x\"\n[material]\nmodel = \"newtonian\"\ndensity = 1000\n";
  std::ofstream(dir / "t.toml") << scenario_with("from = \"bad.toml\"");
  try {
    (void)load_scenario_file(dir / "t.toml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.toml:2"), std::string::npos) << what;
    EXPECT_NE(what.find("summary"), std::string::npos) << what;
  }
}

}  // namespace
