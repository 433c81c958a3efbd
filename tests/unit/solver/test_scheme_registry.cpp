// The solver schemes as components (solver/scheme.hpp): every registered
// scheme is reachable by name from a scenario, declares its own sections,
// and the loader knows them only through the registry.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/error.hpp"
#include "scenario/loader.hpp"
#include "scenario/schema.hpp"
#include "simulation/simulation.hpp"
#include "solver/classic/classic_settings.hpp"
#include "solver/consistent/consistent_settings.hpp"
#include "solver/scheme.hpp"

using namespace mpsoil;

namespace {

const char* kTank = R"([simulation]
dimension = 2
particle_spacing = "20 mm"
end_time = "0.02 s"

[materials.water]
preset = "water"

[[bodies]]
name = "column"
role = "fluid"
material = "water"
shape = "box"
min = [0.0, 0.0]
max = [0.2, 0.2]

[[bodies]]
name = "tank"
role = "fixed_wall"
material = "water"
shape = "box"
wall = "container"
open_faces = ["+y"]
min = [0.0, 0.0]
max = [0.4, 0.3]
)";

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    (void)load_scenario_text(text, "tank.toml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SchemeRegistry, EverySchemeIsChosenByNameAndDeclaresItsSections) {
  const auto& sections = scenario_schema::section_schemas();
  ASSERT_GE(solver_schemes().size(), 2u);
  for (const SchemeInfo& info : solver_schemes()) {
    EXPECT_EQ(find_solver_scheme(info.name), &info);
    for (const params::Schema* s : info.sections())
      EXPECT_NE(std::find(sections.begin(), sections.end(), s), sections.end())
          << "[" << s->name << "] of scheme " << info.name << " is not a scenario section";
    // The scheme the scenario names is the one the loop runs.
    const Scenario sc = load_scenario_text(kTank, "tank.toml", {"solver.scheme=" + info.name});
    EXPECT_EQ(sc.scheme, info.name);
    Simulation sim(sc, {});
    EXPECT_EQ(sim.scheme().name(), info.name);
    sim.step();
    EXPECT_GT(sim.state().time, 0.0);
  }
  EXPECT_EQ(find_solver_scheme("classical"), nullptr);
}

TEST(SchemeRegistry, EachSchemeReadsItsOwnSection) {
  const Scenario sc = load_scenario_text(
      kTank, "tank.toml", {"consistent.penalty=20", "pressure.tolerance=1e-9", "collision.distance=0.4"});
  EXPECT_DOUBLE_EQ(read_consistent_settings(params::section(sc.sections, "consistent")).penalty, 20.0);
  const ClassicSettings classic = read_classic_settings(sc.sections, sc.spacing);
  EXPECT_DOUBLE_EQ(classic.pressure.tolerance, 1e-9);
  EXPECT_DOUBLE_EQ(classic.collision.distance, 0.4 * 0.02);  // given in l0, held in m
}

TEST(SchemeRegistry, AKeyInTheWrongSectionNamesTheSectionsThatHaveIt) {
  // The consistent scheme's keys were in [solver] before it got [consistent].
  std::string msg = error_of(std::string(kTank) + "\n[solver]\nscheme = \"consistent\"\npenalty = 20\n");
  EXPECT_NE(msg.find("unknown key 'penalty' in [solver] ('penalty' is a key of [consistent])"),
            std::string::npos)
      << msg;
  msg = error_of(std::string(kTank) + "\n[solver]\ntolerance = 1e-6\n");
  EXPECT_NE(msg.find("('tolerance' is a key of [pressure], [viscosity], [consistent])"), std::string::npos)
      << msg;
}

TEST(SchemeRegistry, AFeatureASchemeLacksNamesTheSchemesThatHaveIt) {
  const std::string msg = error_of(kTank, {"surface_tension.enabled=true", "solver.scheme=classic"});
  EXPECT_NE(msg.find("needs [solver] scheme = \"consistent\""), std::string::npos) << msg;
  EXPECT_EQ(schemes_supporting(&SchemeInfo::inflow), "\"classic\" or \"consistent\"");
  EXPECT_EQ(schemes_supporting(&SchemeInfo::stress_memory), "\"consistent\"");
}
