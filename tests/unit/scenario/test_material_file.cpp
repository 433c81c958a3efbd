// Material files (scenario/material_file.hpp): a material written as a file
// and taken by `from` is the same material, bit for bit; the table's own
// keys override the file's; every fault names the file, the line and the
// key; a calibrated material under another scheme is warned about.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "core/error.hpp"
#include "scenario/loader.hpp"
#include "scenario/material_file.hpp"
#include "temp_dir.hpp"

using namespace mpsoil;

namespace {

std::string tank(const std::string& material_table, const std::string& scheme = "consistent") {
  return R"([simulation]
dimension = 2
particle_spacing = "20 mm"
end_time = "0.02 s"

[solver]
scheme = ")" +
         scheme + R"("

[materials.soil]
)" + material_table +
         R"(

[materials.water]
preset = "water"

[[bodies]]
name = "heap"
role = "fluid"
material = "soil"
shape = "box"
min = [0.0, 0.0]
max = [0.2, 0.2]

[[bodies]]
name = "tank"
role = "fixed_wall"
material = "water"
shape = "box"
wall = "container"
min = [0.0, 0.0]
max = [0.4, 0.3]
)";
}

void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

const MaterialSpec& soil_of(const Scenario& sc) { return sc.materials[0]; }

std::string error_of(const std::filesystem::path& file) {
  try {
    (void)load_scenario_file(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(MaterialFile, WrittenAndTakenByFromIsTheSameMaterial) {
  mpsoil::testing::TempDir dir;
  const Scenario a = load_scenario_text(tank("model = \"bingham\"\ndensity = 1712.5\nyield_stress = \"61.3 "
                                             "kPa\"\nplastic_viscosity = 18851.2537891\n"
                                             "yield_parameter = 1.3e-4"),
                                        (dir / "a.toml").string());
  toml::table calibrated;
  calibrated.insert("scheme", "consistent");
  calibrated.insert("converged", true);
  write(dir / "material.toml", material_file_text(soil_of(a), calibrated, "# test\n"));
  write(dir / "b.toml", tank("from = \"material.toml\""));
  const Scenario b = load_scenario_file(dir / "b.toml");
  const MaterialSpec &ma = soil_of(a), &mb = soil_of(b);
  EXPECT_EQ(mb.model, "bingham");
  EXPECT_EQ(mb.density, ma.density);  // bit for bit: the file keeps every digit
  for (const char* key : {"yield_stress", "plastic_viscosity", "yield_parameter", "surface_tension"})
    EXPECT_EQ(mb.model_params.real(key), ma.model_params.real(key)) << key;
  EXPECT_EQ(mb.calibrated_scheme, "consistent");
  EXPECT_TRUE(b.warnings.empty());
  // Each value remembers its line in the file (what `mpsoil check` shows).
  EXPECT_EQ(mb.model_params.where("plastic_viscosity").file, (dir / "material.toml").string());
  EXPECT_GT(mb.model_params.where("plastic_viscosity").line, 0);

  // The table's own keys override the file's.
  write(dir / "c.toml", tank("from = \"material.toml\"\nyield_stress = \"30 kPa\""));
  const Scenario c = load_scenario_file(dir / "c.toml");
  EXPECT_DOUBLE_EQ(soil_of(c).model_params.real("yield_stress"), 30e3);
  EXPECT_EQ(soil_of(c).model_params.real("plastic_viscosity"), ma.model_params.real("plastic_viscosity"));

  // Under another scheme than its calibration's: a warning naming both.
  write(dir / "d.toml", tank("from = \"material.toml\"", "classic"));
  const Scenario d = load_scenario_file(dir / "d.toml");
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_NE(
      d.warnings[0].find("calibrated under the consistent scheme, and this scenario runs the classic scheme"),
      std::string::npos)
      << d.warnings[0];
}

TEST(MaterialFile, ABinghamSoilUnderTheClassicSchemeIsWarnedAbout) {
  const std::string soil =
      "model = \"bingham\"\ndensity = 1800\nyield_stress = \"60 kPa\"\n"
      "plastic_viscosity = 18851\nyield_parameter = 1e-4";
  const Scenario classic = load_scenario_text(tank(soil, "classic"), "classic.toml");
  ASSERT_EQ(classic.warnings.size(), 1u);
  EXPECT_NE(classic.warnings[0].find("material 'soil' (bingham) runs under the classic scheme"),
            std::string::npos)
      << classic.warnings[0];
  EXPECT_NE(
      classic.warnings[0].find("18851 Pa*s under the consistent scheme and 30950 Pa*s under the classic"),
      std::string::npos)
      << classic.warnings[0];
  // The consistent scheme, or a Newtonian fluid under the classic one: none.
  EXPECT_TRUE(load_scenario_text(tank(soil, "consistent"), "consistent.toml").warnings.empty());
  EXPECT_TRUE(load_scenario_text(tank("preset = \"water\"", "classic"), "water.toml").warnings.empty());
}

TEST(MaterialFile, FaultsNameTheFileTheLineAndTheKey) {
  mpsoil::testing::TempDir dir;
  write(dir / "missing.toml", tank("from = \"nowhere/material.toml\""));
  std::string msg = error_of(dir / "missing.toml");
  EXPECT_NE(msg.find("missing.toml:10:8: from: "), std::string::npos) << msg;
  EXPECT_NE(msg.find("nowhere/material.toml: cannot open the material file: it does not exist"),
            std::string::npos)
      << msg;

  write(dir / "range.toml",
        "[material]\nmodel = \"bingham\"\ndensity = 1600.0\nyield_stress = 6e4\n"
        "plastic_viscosity = 1e20\nyield_parameter = 1e-4\n");
  write(dir / "a.toml", tank("from = \"range.toml\""));
  msg = error_of(dir / "a.toml");
  EXPECT_NE(msg.find("range.toml:5:21:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("plastic_viscosity: 1e+20 Pa*s is out of range; allowed: (0, 1e+14] Pa*s"),
            std::string::npos)
      << msg;

  write(dir / "model.toml", "[material]\nmodel = \"binghm\"\ndensity = 1600.0\n");
  write(dir / "b.toml", tank("from = \"model.toml\""));
  msg = error_of(dir / "b.toml");
  EXPECT_NE(msg.find("model.toml:2:9:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'bingham'"), std::string::npos) << msg;

  write(dir / "key.toml", "[material]\nmodel = \"newtonian\"\ndensity = 1000.0\nviscosty = 1e-3\n");
  write(dir / "c.toml", tank("from = \"key.toml\""));
  msg = error_of(dir / "c.toml");
  EXPECT_NE(msg.find("key.toml:4:1:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key 'viscosty'"), std::string::npos) << msg;

  write(dir / "nomat.toml", "[calibrated]\nscheme = \"consistent\"\n");
  write(dir / "d.toml", tank("from = \"nomat.toml\""));
  EXPECT_NE(error_of(dir / "d.toml").find("a material file needs a [material] table"), std::string::npos);

  write(dir / "e.toml", tank("from = \"key.toml\"\npreset = \"water\""));
  EXPECT_NE(error_of(dir / "e.toml").find("give either preset or from"), std::string::npos);
}
