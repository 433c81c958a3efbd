#include "core/printable.hpp"

#include <fmt/format.h>

#include <cstdint>

namespace mpsoil {

namespace {
// Length of the valid UTF-8 sequence at text[i] that encodes a printable
// code point (U+00A0 and above), or 0.
std::size_t printable_utf8_length(std::string_view text, std::size_t i) {
  const auto u = static_cast<unsigned char>(text[i]);
  const std::size_t n = u >= 0xf0 && u < 0xf5 ? 4 : u >= 0xe0 ? 3 : u >= 0xc2 && u < 0xe0 ? 2 : 0;
  if (u >= 0xf5 || n == 0 || i + n > text.size()) return 0;
  std::uint32_t cp = u & (0xff >> (n + 1));
  for (std::size_t k = 1; k < n; ++k) {
    const auto c = static_cast<unsigned char>(text[i + k]);
    if ((c & 0xc0) != 0x80) return 0;
    cp = (cp << 6) | (c & 0x3f);
  }
  const bool overlong = (n == 3 && cp < 0x800) || (n == 4 && cp < 0x10000);
  if (overlong || cp < 0xa0 || cp > 0x10ffff || (cp >= 0xd800 && cp < 0xe000)) return 0;
  return n;
}
}  // namespace

std::string printable(std::string_view text, std::size_t max_chars) {
  return escaped(text, max_chars, false);
}

std::string terminal_safe(std::string_view text) { return escaped(text, std::string_view::npos, true); }

std::string escaped(std::string_view text, std::size_t max_chars, bool keep_line_breaks) {
  std::string out;
  std::size_t shown = 0;
  for (std::size_t i = 0; i < text.size();) {
    if (shown == max_chars) {
      out += "...";
      break;
    }
    const auto u = static_cast<unsigned char>(text[i]);
    if ((u >= 0x20 && u < 0x7f) || (keep_line_breaks && (u == '\n' || u == '\t'))) {
      out += text[i++];
    } else if (const std::size_t n = u >= 0x80 ? printable_utf8_length(text, i) : 0; n > 0) {
      out.append(text.substr(i, n));
      i += n;
    } else {
      out += fmt::format("\\x{:02x}", u);
      ++i;
    }
    ++shown;
  }
  return out;
}

}  // namespace mpsoil
