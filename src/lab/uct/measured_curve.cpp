#include "lab/uct/measured_curve.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "core/input_file.hpp"

namespace mpsoil::uct {

Curve read_measured_curve(const std::filesystem::path& path, const std::string& what,
                          bool increasing_strain) {
  return parse_measured_curve(read_input_file(path, InputKind::Curve, fmt::format("measured curve ({})", what)),
                              path.string(), what, increasing_strain);
}

Curve parse_measured_curve(std::string_view text, const std::string& file_name, const std::string& what,
                           bool increasing_strain) {
  if (text.find('\0') != std::string_view::npos)
    throw InputError(SourceLocation{file_name},
                     fmt::format("measured curve ({}): a binary file, not a CSV of strain and stress", what));
  std::istringstream in{std::string(text)};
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
          SourceLocation{file_name, lineno, 1},
          fmt::format("measured curve ({}): expected two numbers, strain [-] and stress [Pa]", what));
    }
    if (!std::isfinite(e) || !std::isfinite(s))
      throw InputError(SourceLocation{file_name, lineno, 1},
                       fmt::format("measured curve ({}): strain and stress must be finite numbers", what));
    if (increasing_strain && !pts.empty() && e <= pts.back().first)
      throw InputError(
          SourceLocation{file_name, lineno, 1},
          fmt::format("measured curve ({}): strain {:g} does not increase (the row before has {:g}); "
                      "a target curve must list strictly increasing strains",
                      what, e, pts.back().first));
    pts.emplace_back(e, s);
  }
  if (pts.empty())
    throw InputError(fmt::format("{}: no data rows (strain, stress) ({})", file_name, what));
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
