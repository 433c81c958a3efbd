#include "lab/uct/measured_curve.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace mpsoil::uct {

Curve read_measured_curve(const std::filesystem::path& path, const std::string& what,
                          bool increasing_strain) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open the measured curve ({})", path.string(), what));
  Curve pts;
  std::string line;
  int lineno = 0;
  bool first = true;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    double e, s;
    const bool header_allowed = first;
    first = false;
    if (!(ss >> e >> s)) {
      if (header_allowed) continue;  // the first line may be a header
      throw InputError(
          SourceLocation{path.string(), lineno, 1},
          fmt::format("measured curve ({}): expected two numbers, strain [-] and stress [Pa]", what));
    }
    if (!std::isfinite(e) || !std::isfinite(s))
      throw InputError(SourceLocation{path.string(), lineno, 1},
                       fmt::format("measured curve ({}): strain and stress must be finite numbers", what));
    if (increasing_strain && !pts.empty() && e <= pts.back().first)
      throw InputError(
          SourceLocation{path.string(), lineno, 1},
          fmt::format("measured curve ({}): strain {:g} does not increase (the row before has {:g}); "
                      "a target curve must list strictly increasing strains",
                      what, e, pts.back().first));
    pts.emplace_back(e, s);
  }
  if (pts.empty())
    throw InputError(fmt::format("{}: no data rows (strain, stress) ({})", path.string(), what));
  return pts;
}

std::optional<double> interpolate(const Curve& curve, double strain) {
  if (curve.empty() || strain < curve.front().first || strain > curve.back().first) return std::nullopt;
  const auto hi = std::lower_bound(curve.begin(), curve.end(), strain,
                                   [](const std::pair<double, double>& p, double e) { return p.first < e; });
  if (hi == curve.begin()) return hi->second;
  const auto lo = hi - 1;
  const double w = (strain - lo->first) / (hi->first - lo->first);
  return lo->second + w * (hi->second - lo->second);
}

}  // namespace mpsoil::uct
