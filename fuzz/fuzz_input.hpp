#pragma once
// Shared by the fuzz targets: the libFuzzer entry point's signature and the
// split of an input into a TOML document and --set overrides.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace mpsoil::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// An input is a TOML document, optionally followed by a line "%%" and one
// --set override per line ("simulation.end_time=2 s"), so that both the file
// and the command line are fuzzed through the same loader.
struct DocumentAndOverrides {
  std::string_view document;
  std::vector<std::string> overrides;
};

inline DocumentAndOverrides split_overrides(std::string_view text) {
  DocumentAndOverrides out{text, {}};
  constexpr std::string_view kMarker = "\n%%\n";
  const std::size_t at = text.find(kMarker);
  if (at == std::string_view::npos) return out;
  out.document = text.substr(0, at + 1);
  std::string_view rest = text.substr(at + kMarker.size());
  while (!rest.empty()) {
    const std::size_t nl = rest.find('\n');
    const std::string_view line = rest.substr(0, nl);
    if (!line.empty()) out.overrides.emplace_back(line);
    if (nl == std::string_view::npos) break;
    rest.remove_prefix(nl + 1);
  }
  return out;
}

}  // namespace mpsoil::fuzz
