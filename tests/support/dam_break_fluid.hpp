#pragma once
// Shared pieces of the dam-break verification cases (2-D and 3-D columns
// against Martin & Moyce, Koshizuka & Oka and Lobovsky et al.): the
// published fronts of tests/data/dam_break_front_references.csv and what
// the records follow over the fluid particles after a step.
#include <algorithm>
#include <array>
#include <cstddef>
#include <fstream>
#include <string>
#include <vector>

#include "particles/particle_set.hpp"

namespace mpsoil::testing {

// (T, Z) of one source in tests/data/dam_break_front_references.csv
// (Martin & Moyce 1952, Fig. 3, n^2 = 2, both columns; Koshizuka & Oka
// 1996, their experiment and their MPS computation), shared with
// scripts/dam-break-front-study.sh.
inline std::vector<std::array<double, 2>> front_reference(const std::string& source) {
  std::ifstream in(MPSOIL_SOURCE_DIR "/tests/data/dam_break_front_references.csv");
  std::vector<std::array<double, 2>> points;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("source,", 0) == 0) continue;
    const auto c1 = line.find(','), c2 = line.find(',', c1 + 1);
    if (line.substr(0, c1) == source)
      points.push_back({std::stod(line.substr(c1 + 1, c2 - c1 - 1)), std::stod(line.substr(c2 + 1))});
  }
  return points;
}

// For the floor at 0 and gravity along the last axis (y in 2-D, z in 3-D):
// the front (right edge x + l0/2 of the furthest particle within 2 l0 of
// the floor: the leading particle stands for a cell l0 wide), and per unit
// depth the kinetic and potential energy and the horizontal momentum, with
// `mass` each particle's mass per unit depth.
struct FluidMeasures {
  double front = 0.0, kinetic = 0.0, potential = 0.0, momentum_x = 0.0;
};

inline FluidMeasures measure_fluid(const ParticleSet& ps, int dimension, double l0, double mass) {
  const std::vector<double>& height = dimension == 2 ? ps.y : ps.z;
  FluidMeasures m;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.role[i] != ParticleRole::Fluid) continue;
    if (height[i] < 2 * l0) m.front = std::max(m.front, ps.x[i] + 0.5 * l0);
    m.kinetic += 0.5 * mass * (ps.vx[i] * ps.vx[i] + ps.vy[i] * ps.vy[i] + ps.vz[i] * ps.vz[i]);
    m.potential += mass * 9.81 * height[i];
    m.momentum_x += mass * ps.vx[i];
  }
  return m;
}

}  // namespace mpsoil::testing
