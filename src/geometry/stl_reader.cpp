#include "geometry/stl_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <system_error>

#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/text.hpp"

namespace mpsoil {

static_assert(std::endian::native == std::endian::little, "the binary STL reader assumes a little-endian host");

std::string TriangleSoup::where(std::size_t t) const {
  if (t < lines.size()) return fmt::format("triangle {} (line {})", t + 1, lines[t]);
  return fmt::format("triangle {}", t + 1);
}

namespace {

constexpr std::size_t kBinaryHeader = 84;  // 80-byte header + uint32 count
constexpr std::size_t kBinaryRecord = 50;  // normal, 3 vertices (12 float32), uint16 attribute

bool is_text_byte(unsigned char c) { return c >= 0x20 || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

bool starts_with_solid(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
  const std::string_view rest = bytes.substr(i);
  return rest.size() >= 5 && iequals(rest.substr(0, 5), "solid") &&
         (rest.size() == 5 || std::isspace(static_cast<unsigned char>(rest[5])));
}

std::uint32_t read_u32(const char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

TriangleSoup parse_binary(std::string_view bytes, std::uint32_t count) {
  TriangleSoup soup;
  soup.binary = true;
  soup.triangles.resize(count);  // count checked against the file size by the caller
  for (std::size_t t = 0; t < count; ++t) {
    const char* rec = bytes.data() + kBinaryHeader + t * kBinaryRecord;
    float f[12];
    std::memcpy(f, rec, sizeof f);
    for (std::size_t v = 0; v < 3; ++v)
      for (std::size_t a = 0; a < 3; ++a) soup.triangles[t][v][a] = static_cast<double>(f[3 + 3 * v + a]);
  }
  return soup;
}

// Whitespace-separated tokens of an ASCII STL, with their line numbers.
class Tokens {
 public:
  Tokens(std::string_view text, const std::string& name) : text_(text), name_(name) {}

  // The next token, or "" at the end of the file.
  std::string_view next() {
    skip_space();
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    token_line_ = line_;
    return text_.substr(start, pos_ - start);
  }
  // Skips the rest of the current line (the name after 'solid'/'endsolid').
  void skip_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }
  bool at_end() {
    skip_space();
    return pos_ >= text_.size();
  }
  int line() const { return token_line_; }

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(SourceLocation{name_, token_line_}, fmt::format("ASCII STL: {}", what));
  }
  void expect(std::string_view keyword, std::string_view context) {
    const std::string_view t = next();
    if (!iequals(t, keyword))
      fail(fmt::format("expected '{}' {}, found {}", keyword, context,
                       t.empty() ? std::string("the end of the file") : fmt::format("'{}'", t)));
  }
  double number(std::string_view what) {
    std::string_view t = next();
    if (t.empty()) fail(fmt::format("the file ends where {} was expected", what));
    if (t.front() == '+') t.remove_prefix(1);
    double v = 0.0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    // Out of range (e.g. 1e999) is reported as non-finite by the mesh check, not here.
    if (ec == std::errc::result_out_of_range) return t.front() == '-' ? -HUGE_VAL : HUGE_VAL;
    if (ec != std::errc() || end != t.data() + t.size())
      fail(fmt::format("'{}' is not a number (expected {})", t, what));
    return v;
  }

 private:
  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  std::string_view text_;
  const std::string& name_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int token_line_ = 1;
};

TriangleSoup parse_ascii(std::string_view text, const std::string& name) {
  TriangleSoup soup;
  Tokens tok(text, name);
  bool any_solid = false;
  while (!tok.at_end()) {
    tok.expect("solid", any_solid ? "after 'endsolid' (or the end of the file)" : "at the start of an ASCII STL");
    tok.skip_line();
    any_solid = true;
    for (;;) {
      const std::string_view t = tok.next();
      if (iequals(t, "endsolid")) {
        tok.skip_line();
        break;
      }
      if (!iequals(t, "facet"))
        tok.fail(fmt::format("expected 'facet' or 'endsolid', found {}",
                             t.empty() ? std::string("the end of the file") : fmt::format("'{}'", t)));
      const auto line = static_cast<std::uint32_t>(tok.line());
      tok.expect("normal", "after 'facet'");
      for (int a = 0; a < 3; ++a) tok.number("a component of the facet normal");
      tok.expect("outer", "after the facet normal");
      tok.expect("loop", "after 'outer'");
      Triangle tri{};
      for (auto& v : tri) {
        tok.expect("vertex", "(a facet has exactly three vertices)");
        for (auto& c : v) c = tok.number("a vertex coordinate");
      }
      tok.expect("endloop", "after the third vertex (a facet has exactly three vertices)");
      tok.expect("endfacet", "after 'endloop'");
      soup.triangles.push_back(tri);
      soup.lines.push_back(line);
    }
  }
  return soup;
}

}  // namespace

TriangleSoup parse_stl(std::string_view bytes, const std::string& name) {
  const SourceLocation file{name};
  if (bytes.empty()) throw InputError(file, "the file is empty (0 bytes): not an STL file");

  std::uint32_t count = 0;
  std::uint64_t expected = 0;
  if (bytes.size() >= kBinaryHeader) {
    count = read_u32(bytes.data() + 80);
    expected = kBinaryHeader + std::uint64_t{count} * kBinaryRecord;
    if (expected == bytes.size()) {
      if (count == 0) throw InputError(file, "binary STL with no triangles (its triangle count is 0)");
      return parse_binary(bytes, count);
    }
  }
  const bool text = std::all_of(bytes.begin(), bytes.end(), [](char c) { return is_text_byte(static_cast<unsigned char>(c)); });
  if (text && starts_with_solid(bytes)) {
    TriangleSoup soup = parse_ascii(bytes, name);
    if (soup.triangles.empty()) throw InputError(file, "ASCII STL with no facets: there are no triangles to read");
    return soup;
  }
  if (text)
    throw InputError(file, "a text file that is not an ASCII STL: an ASCII STL starts with the keyword 'solid', "
                           "this one does not (check that the mesh path names the STL file)");
  if (bytes.size() < kBinaryHeader)
    throw InputError(file, fmt::format("not an STL file: {} bytes is too short for a binary STL (its header and "
                                       "triangle count take 84 bytes), and it is not text",
                                       bytes.size()));
  throw InputError(file, fmt::format("binary STL whose size does not match its triangle count: it declares {} "
                                     "triangles, which take 84 + 50 x {} = {} bytes, but the file has {} bytes "
                                     "({}); the file is damaged",
                                     count, count, expected, bytes.size(),
                                     expected > bytes.size() ? "truncated, or the count is too large"
                                                             : "the count is too small, or there are extra bytes"));
}

TriangleSoup read_stl(const std::filesystem::path& path) {
  return parse_stl(read_input_file(path, InputKind::Mesh), path.string());
}

}  // namespace mpsoil
