#include "app/commands.hpp"

namespace mpsoil::app {

// A small 2-D dam break: a water column collapsing in an open tank. Quick,
// and it touches every part of the pipeline (materials, fluid body,
// container wall, neighbour search, pressure solve, output). The paper's
// UCT replaces it once that test exists.
const char* default_scenario_toml() {
  return R"(# Built-in default case of mpsoil: a 2-D dam break in an open tank.
[simulation]
dimension = 2
particle_spacing = "20 mm"
end_time = "1 s"

[time_step]
dt_max = "1 ms"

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
