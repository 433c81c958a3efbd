#include "simulation/state_check.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace mpsoil {

void check_state(const ParticleSet& ps, const Domain& domain, int dimension, std::uint64_t step,
                 double time) {
  // 0: fine, 1: a non-finite value, 2: outside the domain.
  const auto fault = [&](std::size_t i) {
    if (ps.role[i] != ParticleRole::Fluid) return 0;
    const double s = ps.x[i] + ps.y[i] + ps.z[i] + ps.vx[i] + ps.vy[i] + ps.vz[i] + ps.pressure[i];
    if (!std::isfinite(s)) return 1;
    const double p[3] = {ps.x[i], ps.y[i], ps.z[i]};
    for (int a = 0; a < dimension; ++a)
      if (!domain.periodic[a] && (p[a] < domain.lo[a] || p[a] > domain.hi[a])) return 2;
    return 0;
  };
  // The check runs every step and almost always passes: a parallel pass
  // looks, and only a failed one collects the ids, in order.
  if (parallel_max(ps.size(), [&](std::size_t i) { return double(fault(i)); }) == 0.0) return;
  std::vector<std::uint32_t> bad_value, outside;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const int f = fault(i);
    if (f == 1) bad_value.push_back(ps.id[i]);
    if (f == 2) outside.push_back(ps.id[i]);
  }
  auto ids = [](std::vector<std::uint32_t> v) {
    std::sort(v.begin(), v.end());
    const std::size_t shown = std::min<std::size_t>(v.size(), 10);
    return fmt::format("{}{}", fmt::join(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(shown), ", "),
                       v.size() > shown ? fmt::format(" and {} more", v.size() - shown) : "");
  };
  if (!bad_value.empty())
    throw NumericalFault(
        fmt::format(
            "step {}, t = {:.6g} s: non-finite position, velocity or pressure on {} particle(s), ids {}",
            step, time, bad_value.size(), ids(bad_value)),
        bad_value);
  if (!outside.empty())
    throw NumericalFault(fmt::format("step {}, t = {:.6g} s: {} particle(s) left the domain, ids {}", step,
                                     time, outside.size(), ids(outside)),
                         outside);
}

}  // namespace mpsoil
