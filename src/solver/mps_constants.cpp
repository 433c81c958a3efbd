#include "solver/mps_constants.hpp"

#include <algorithm>
#include <cmath>

#include "mps/lattice.hpp"

namespace mpsoil {

MpsConstants make_mps_constants(int dimension, double spacing, double r_nd, double r_lap) {
  MpsConstants c;
  c.dimension = dimension;
  c.spacing = spacing;
  c.r_nd = r_nd;
  c.r_lap = r_lap;
  c.r_max = std::max(c.r_nd, c.r_lap);
  const LatticeConstants nd = lattice_constants(dimension, spacing, c.r_nd);
  const LatticeConstants lap = lattice_constants(dimension, spacing, c.r_lap);
  c.n0_nd = nd.n0;
  c.neighbours_nd = nd.neighbours;
  c.n0_lap = lap.n0;
  c.lambda = lap.lambda;
  c.grad_coef = dimension / c.n0_nd;
  c.lap_coef = 2.0 * dimension / (c.n0_lap * c.lambda);
  c.volume = std::pow(spacing, dimension);
  return c;
}

}  // namespace mpsoil
