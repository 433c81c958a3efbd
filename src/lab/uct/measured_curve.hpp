#pragma once
// A measured stress-strain curve from a CSV file: two numbers per line,
// axial strain [-] and axial stress [Pa]; '#' comments, blank lines and one
// header line are allowed. Used to overlay a laboratory curve on a UCT plot
// and as a calibration target.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace mpsoil::uct {

using Curve = std::vector<std::pair<double, double>>;  // (strain, stress)

// Throws InputError with file:line for anything else. `what` names the
// input in messages ("[uct] measured", "[calibrate] target_curve"). With
// `increasing_strain`, strain must rise strictly from row to row (a
// calibration target must be a function of strain).
// The file is read through read_input_file (a regular file, within the curve
// limit).
Curve read_measured_curve(const std::filesystem::path& path, const std::string& what, bool increasing_strain);
// The same from the file's bytes; `file_name` is used in messages only.
Curve parse_measured_curve(std::string_view text, const std::string& file_name, const std::string& what,
                           bool increasing_strain);

// Linear interpolation of a curve with increasing strain; nullopt outside it.
std::optional<double> interpolate(const Curve& curve, double strain);

}  // namespace mpsoil::uct
