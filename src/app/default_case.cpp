#include "app/commands.hpp"

namespace mpsoil::app {

// A small 2-D water column in an open tank: quick to set up, and it touches
// every part of the pipeline (materials, fluid body, container wall, MPS
// fields, output). The paper's UCT replaces it once that test exists.
const char* default_scenario_toml() {
  return R"(# Built-in default case of mpsoil: a 2-D water column in an open tank.
[simulation]
dimension = 2
particle_spacing = "10 mm"
end_time = "1 s"

[materials.water]
preset = "water"

[[bodies]]
name = "column"
role = "fluid"
material = "water"
shape = "box"
min = [0.0, 0.0]
max = [0.2, 0.4]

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
}

}  // namespace mpsoil::app
