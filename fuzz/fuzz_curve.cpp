// Fuzz target: the measured-curve reader (lab/uct/measured_curve) from the
// bytes of a CSV, both as an overlay ([uct] measured, any strains) and as a
// calibration target ([calibrate] target_curve, strictly increasing strains),
// then uct::interpolate on the target curve at its nodes, between them,
// just outside it and at a few fixed strains. An InputError is the expected
// answer to a broken file; any other exception, a crash, a hang, a leak or
// UB is a bug, and so is a result that breaks what the reader promises:
// a curve with at least one row, finite numbers, strictly increasing strains
// when asked for, the same rows either way, and interpolate giving a value
// inside the curve (between the two neighbouring stresses) and none outside.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>

#include "core/error.hpp"
#include "fuzz_input.hpp"
#include "lab/uct/measured_curve.hpp"

namespace uct = mpsoil::uct;

namespace {

std::optional<uct::Curve> parse(std::string_view text, bool increasing) {
  try {
    return uct::parse_measured_curve(text, "fuzz.csv",
                                     increasing ? "[calibrate] target_curve" : "[uct] measured", increasing);
  } catch (const mpsoil::InputError&) {
    return std::nullopt;
  }
}

void check_rows(const uct::Curve& c, bool increasing) {
  if (c.empty()) std::abort();  // an empty curve is an InputError
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!std::isfinite(c[i].first) || !std::isfinite(c[i].second)) std::abort();
    if (increasing && i > 0 && !(c[i].first > c[i - 1].first)) std::abort();
  }
}

// Far from overflow: every difference and ratio interpolate forms is finite,
// so its value must be a number between the neighbouring stresses (up to
// rounding).
constexpr double kModerate = 1e150;

bool moderate(const uct::Curve& c) {
  return std::all_of(c.begin(), c.end(), [](const auto& p) {
    return std::fabs(p.first) < kModerate && std::fabs(p.second) < kModerate;
  });
}

void check_between(const std::optional<double>& v, double a, double b) {
  if (!v) std::abort();
  const double lo = std::min(a, b), hi = std::max(a, b);
  const double slack = 1e-9 * (std::fabs(a) + std::fabs(b)) + 1e-300;
  if (!std::isfinite(*v) || *v < lo - slack || *v > hi + slack) std::abort();
}

void check_interpolate(const uct::Curve& c) {
  const bool exact = moderate(c);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Outside the curve: nothing.
  if (uct::interpolate(c, std::nextafter(c.front().first, -kInf))) std::abort();
  if (uct::interpolate(c, std::nextafter(c.back().first, kInf))) std::abort();
  if (uct::interpolate(c, -kInf) || uct::interpolate(c, kInf)) std::abort();
  // At the first node: its stress.
  if (uct::interpolate(c, c.front().first) != c.front().second) std::abort();
  // At the nodes and between them (the first rows and the last, not all of a long curve).
  for (std::size_t i = 1; i < c.size(); ++i) {
    if (i > 8 && i + 8 < c.size()) continue;
    const auto& [e0, s0] = c[i - 1];
    const auto& [e1, s1] = c[i];
    const std::optional<double> at_node = uct::interpolate(c, e1);
    if (exact) check_between(at_node, s0, s1);
    // Halfway, where rounding leaves it strictly between the two nodes (two
    // neighbouring subnormals have nothing between them).
    const double half = e0 / 2 + e1 / 2;
    const std::optional<double> mid = uct::interpolate(c, half);
    if (!at_node || !mid) std::abort();
    if (exact && e0 < half && half < e1) check_between(mid, s0, s1);
  }
  // A few strains a UCT reports (0, 1 %, 5 %, 15 %) and NaN: no crash, a
  // value exactly when the strain lies inside the curve.
  for (const double e : {0.0, 0.01, 0.05, 0.15}) {
    const bool inside = e >= c.front().first && e <= c.back().first;
    if (uct::interpolate(c, e).has_value() != inside) std::abort();
  }
  (void)uct::interpolate(c, std::numeric_limits<double>::quiet_NaN());
  (void)uct::interpolate(uct::Curve{}, 0.0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = mpsoil::fuzz::as_text(data, size);
  const std::optional<uct::Curve> any = parse(text, false);
  const std::optional<uct::Curve> target = parse(text, true);
  if (any) check_rows(*any, false);
  if (target) {
    check_rows(*target, true);
    // The increasing-strain check only refuses more: it never changes a row.
    if (!any || *any != *target) std::abort();
    check_interpolate(*target);
  }
  return 0;
}
