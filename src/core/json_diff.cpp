#include "core/json_diff.hpp"

#include <fmt/format.h>

#include <sstream>

namespace mpsoil {

namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string text_difference(const std::string& was, const std::string& now) {
  const auto a = lines_of(was), b = lines_of(now);
  std::size_t k = 0;
  while (k < a.size() && k < b.size() && a[k] == b[k]) ++k;
  const auto line = [](const std::vector<std::string>& v, std::size_t i) {
    return i < v.size() ? fmt::format("\"{}\"", v[i]) : std::string("(end of text)");
  };
  return fmt::format("line {} was {}, now {}", k + 1, line(a, k), line(b, k));
}

void walk(const std::string& path, const nlohmann::json& was, const nlohmann::json& now,
          std::vector<std::string>& out) {
  if (was.is_object() && now.is_object()) {
    for (const auto& [key, value] : now.items()) {
      const std::string p = path.empty() ? key : path + "." + key;
      if (!was.contains(key))
        out.push_back(fmt::format("{}: new, {}", p, value.dump()));
      else
        walk(p, was.at(key), value, out);
    }
    for (const auto& [key, value] : was.items())
      if (!now.contains(key))
        out.push_back(
            fmt::format("{}: was {}, now absent", path.empty() ? key : path + "." + key, value.dump()));
    return;
  }
  if (was == now) return;
  const std::string name = path.empty() ? "(the whole document)" : path;
  if (was.is_string() && now.is_string()) {
    const auto& a = was.get_ref<const std::string&>();
    const auto& b = now.get_ref<const std::string&>();
    if (a.find('\n') != std::string::npos || b.find('\n') != std::string::npos) {
      out.push_back(fmt::format("{}: {}", name, text_difference(a, b)));
      return;
    }
  }
  out.push_back(fmt::format("{}: was {}, now {}", name, was.dump(), now.dump()));
}

}  // namespace

std::vector<std::string> json_differences(const nlohmann::json& was, const nlohmann::json& now) {
  std::vector<std::string> out;
  walk("", was, now, out);
  return out;
}

}  // namespace mpsoil
