#include "lab/uct/jis_a1216.hpp"

#include <algorithm>

namespace mpsoil::uct {

namespace {
// Stress at a strain, linear between points (the curve's strain increases).
double stress_at(std::span<const CurvePoint> c, double strain) {
  if (strain <= c.front().strain) return c.front().stress;
  for (std::size_t k = 1; k < c.size(); ++k)
    if (c[k].strain >= strain) {
      const double f = (strain - c[k - 1].strain) / (c[k].strain - c[k - 1].strain);
      return c[k - 1].stress + f * (c[k].stress - c[k - 1].stress);
    }
  return c.back().stress;
}
}  // namespace

std::optional<Strength> evaluate_strength(std::span<const CurvePoint> c) {
  if (c.empty()) return std::nullopt;
  Strength s;
  std::size_t best = 0;
  std::size_t last = 0;  // last point at or below the 15 % limit
  for (std::size_t k = 0; k < c.size() && c[k].strain <= kJisStrainLimit + 1e-12; ++k) {
    last = k;
    if (c[k].stress > c[best].stress) best = k;
  }
  // A maximum is a peak only if the stress falls after it (within the
  // limit); a curve still rising at 15 % takes its value there.
  const bool reaches_limit = c.back().strain >= kJisStrainLimit - 1e-12;
  if (best == last && reaches_limit) {
    s.qu = stress_at(c, kJisStrainLimit);
    s.strain_at_qu = kJisStrainLimit;
  } else {
    s.qu = c[best].stress;
    s.strain_at_qu = c[best].strain;
    s.peak_found = best < last;
  }
  if (!(s.qu > 0.0)) return std::nullopt;
  // eps50: the first crossing of qu/2, from (0, 0) through the curve.
  const double half = 0.5 * s.qu;
  double prev_e = 0.0, prev_s = 0.0;
  for (const CurvePoint& p : c) {
    if (p.stress >= half) {
      const double f = p.stress > prev_s ? (half - prev_s) / (p.stress - prev_s) : 1.0;
      s.strain_50 = prev_e + f * (p.strain - prev_e);
      break;
    }
    prev_e = p.strain;
    prev_s = p.stress;
  }
  s.e50 = s.strain_50 > 0.0 ? half / s.strain_50 : 0.0;
  return s;
}

bool jis_may_stop(std::span<const CurvePoint> c) {
  if (c.empty()) return false;
  if (c.back().strain >= kJisStrainLimit) return true;
  std::size_t best = 0;
  for (std::size_t k = 0; k < c.size(); ++k)
    if (c[k].stress > c[best].stress) best = k;
  if (best + 1 == c.size() || c[best].stress <= 0.0) return false;
  return c.back().strain >= c[best].strain + 0.02 || c.back().stress <= (2.0 / 3.0) * c[best].stress;
}

}  // namespace mpsoil::uct
