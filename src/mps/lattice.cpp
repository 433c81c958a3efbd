#include "mps/lattice.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "mps/kernel.hpp"

namespace mpsoil {

LatticeConstants lattice_constants(int dim, double l0, double R) {
  if (dim != 2 && dim != 3) throw std::invalid_argument(fmt::format("lattice_constants: dimension {} is not 2 or 3", dim));
  if (!(l0 > 0.0) || !(R > 0.0) || !std::isfinite(l0) || !std::isfinite(R)) {
    throw std::invalid_argument(fmt::format("lattice_constants: need l0 > 0 and R > 0, got l0 = {}, R = {}", l0, R));
  }
  const double ratio = R / l0;
  const double ratio2 = ratio * ratio;
  const int reach = static_cast<int>(std::ceil(ratio));
  const int kz_reach = dim == 3 ? reach : 0;
  double sum_w = 0.0, sum_wr2 = 0.0;
  int count = 0;
  for (int kz = -kz_reach; kz <= kz_reach; ++kz) {
    for (int ky = -reach; ky <= reach; ++ky) {
      for (int kx = -reach; kx <= reach; ++kx) {
        const int k2 = kx * kx + ky * ky + kz * kz;
        if (k2 == 0 || !(static_cast<double>(k2) < ratio2)) continue;
        const double r = l0 * std::sqrt(static_cast<double>(k2));
        const double w = weight(r, R);
        sum_w += w;
        sum_wr2 += w * r * r;
        ++count;
      }
    }
  }
  LatticeConstants c;
  c.n0 = sum_w;
  c.lambda = sum_w > 0.0 ? sum_wr2 / sum_w : 0.0;
  c.neighbours = count;
  return c;
}

}  // namespace mpsoil
