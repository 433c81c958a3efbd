#include "solver/mps_constants.hpp"

#include <algorithm>
#include <cmath>

#include "mps/lattice.hpp"

namespace mpsoil {

MpsConstants make_mps_constants(const Scenario& sc) {
  MpsConstants c;
  c.dimension = sc.dimension;
  c.spacing = sc.spacing;
  c.r_nd = sc.radius_number_density;
  c.r_lap = sc.radius_laplacian;
  c.r_max = std::max(c.r_nd, c.r_lap);
  const LatticeConstants nd = lattice_constants(sc.dimension, sc.spacing, c.r_nd);
  const LatticeConstants lap = lattice_constants(sc.dimension, sc.spacing, c.r_lap);
  c.n0_nd = nd.n0;
  c.neighbours_nd = nd.neighbours;
  c.n0_lap = lap.n0;
  c.lambda = lap.lambda;
  c.grad_coef = sc.dimension / c.n0_nd;
  c.lap_coef = 2.0 * sc.dimension / (c.n0_lap * c.lambda);
  c.volume = std::pow(sc.spacing, sc.dimension);
  return c;
}

}  // namespace mpsoil
