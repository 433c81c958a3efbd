#include "output/vtu_writer.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "output/atomic_file.hpp"
#include "output/xml_util.hpp"
#include "particles/particle_set.hpp"

namespace mpsoil {

namespace {

static_assert(std::endian::native == std::endian::little || std::endian::native == std::endian::big,
              "mixed-endian hosts are not supported");
constexpr const char* kByteOrder = std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
static_assert(sizeof(ParticleRole) == 1, "role is written as UInt8 straight from memory");

constexpr std::uint8_t kVtkVertex = 1;  // VTK_VERTEX cell type

// Particles converted per chunk for the arrays that are not stored as-is
// (interleaved xyz, generated connectivity). 64 Ki points x 3 doubles is
// 1.5 MiB: big enough to amortise the system call, small enough to stay in
// cache and not to double the memory footprint of a large frame.
constexpr std::size_t kChunk = std::size_t{1} << 16;

template <class T> constexpr const char* vtk_type();
template <> constexpr const char* vtk_type<double>() { return "Float64"; }
template <> constexpr const char* vtk_type<std::int64_t>() { return "Int64"; }
template <> constexpr const char* vtk_type<std::uint8_t>() { return "UInt8"; }
template <> constexpr const char* vtk_type<std::uint16_t>() { return "UInt16"; }
template <> constexpr const char* vtk_type<std::uint32_t>() { return "UInt32"; }

// One DataArray: its XML description and how to emit its binary payload.
struct Block {
  enum class Section { Field, Point, Points, Cells } section;
  std::string name;
  const char* type;
  int components;
  std::size_t tuples;
  std::uint64_t bytes;
  std::function<void(AtomicFileWriter&)> emit;
  std::uint64_t offset = 0;  // from the byte after the `_` marker
};

template <class T>
Block direct_block(Block::Section s, std::string name, const std::vector<T>& v) {
  const T* data = v.data();
  const std::size_t n = v.size();
  return {s, std::move(name), vtk_type<T>(), 1, n, n * sizeof(T),
          [data, n](AtomicFileWriter& w) { w.write(data, n * sizeof(T)); }};
}

// Interleaves three SoA component arrays into xyz tuples, chunk by chunk.
Block vec3_block(Block::Section s, std::string name, const std::vector<double>& a, const std::vector<double>& b,
                 const std::vector<double>& c, std::vector<double>& scratch) {
  const std::size_t n = a.size();
  return {s, std::move(name), "Float64", 3, n, 3 * n * sizeof(double), [&a, &b, &c, n, &scratch](AtomicFileWriter& w) {
            for (std::size_t begin = 0; begin < n; begin += kChunk) {
              const std::size_t m = std::min(kChunk, n - begin);
              double* out = scratch.data();
              for (std::size_t k = 0; k < m; ++k) {
                out[3 * k + 0] = a[begin + k];
                out[3 * k + 1] = b[begin + k];
                out[3 * k + 2] = c[begin + k];
              }
              w.write(out, 3 * m * sizeof(double));
            }
          }};
}

// Connectivity (i) or offsets (i + 1) for one vertex cell per particle.
// Generated rather than stored: it is the same for every frame of a size.
Block index_block(std::string name, std::size_t n, std::int64_t shift) {
  return {Block::Section::Cells, std::move(name), "Int64", 1, n, n * sizeof(std::int64_t),
          [n, shift](AtomicFileWriter& w) {
            std::vector<std::int64_t> tmp(std::min(kChunk, n));
            for (std::size_t begin = 0; begin < n; begin += kChunk) {
              const std::size_t m = std::min(kChunk, n - begin);
              for (std::size_t k = 0; k < m; ++k) tmp[k] = static_cast<std::int64_t>(begin + k) + shift;
              w.write(tmp.data(), m * sizeof(std::int64_t));
            }
          }};
}

void check_consistent(const ParticleSet& ps) {
  const std::size_t n = ps.size();
  const bool ok = ps.x.size() == n && ps.y.size() == n && ps.z.size() == n && ps.vx.size() == n &&
                  ps.vy.size() == n && ps.vz.size() == n && ps.pressure.size() == n &&
                  ps.number_density.size() == n && ps.material.size() == n && ps.body.size() == n &&
                  ps.role.size() == n;
  if (!ok) throw std::invalid_argument("write_vtu: ParticleSet arrays have different lengths");
}

void check_extra(std::span<const PointField> extra, std::size_t n) {
  static constexpr std::string_view kBuiltin[] = {"velocity", "pressure", "number_density", "material",
                                                  "role",     "id",       "body"};
  for (std::size_t i = 0; i < extra.size(); ++i) {
    const PointField& f = extra[i];
    if (f.name.empty()) throw std::invalid_argument("write_vtu: extra point field with an empty name");
    if (f.components < 1) {
      throw std::invalid_argument(fmt::format("write_vtu: field '{}' has {} components", f.name, f.components));
    }
    if (f.values.size() != n * static_cast<std::size_t>(f.components)) {
      throw std::invalid_argument(fmt::format("write_vtu: field '{}' has {} values, expected {} ({} particles x {})",
                                              f.name, f.values.size(), n * static_cast<std::size_t>(f.components), n,
                                              f.components));
    }
    // Readers look arrays up by name; a duplicate would silently hide one.
    const bool builtin = std::find(std::begin(kBuiltin), std::end(kBuiltin), f.name) != std::end(kBuiltin);
    bool dup = builtin;
    for (std::size_t j = 0; j < i && !dup; ++j) dup = extra[j].name == f.name;
    if (dup) throw std::invalid_argument(fmt::format("write_vtu: point field '{}' given twice", f.name));
  }
}

void append_array_xml(std::string& xml, const Block& b, std::string_view indent) {
  xml += fmt::format("{}<DataArray type=\"{}\" Name=\"{}\"", indent, b.type, xml_escape(b.name));
  if (b.components != 1 || b.section == Block::Section::Points) {
    xml += fmt::format(" NumberOfComponents=\"{}\"", b.components);
  }
  if (b.section == Block::Section::Field) xml += fmt::format(" NumberOfTuples=\"{}\"", b.tuples);
  xml += fmt::format(" format=\"appended\" offset=\"{}\"/>\n", b.offset);
}

}  // namespace

std::size_t write_vtu(const std::filesystem::path& path, const ParticleSet& ps, double time,
                      std::span<const PointField> extra) {
  if (!std::isfinite(time)) throw std::invalid_argument(fmt::format("write_vtu: time {} is not finite", time));
  check_consistent(ps);
  const std::size_t n = ps.size();
  check_extra(extra, n);

  std::vector<double> scratch(3 * std::min(kChunk, std::max<std::size_t>(n, 1)));
  const double time_value = time;

  using S = Block::Section;
  std::vector<Block> blocks;
  blocks.reserve(12 + extra.size());
  blocks.push_back({S::Field, "TimeValue", "Float64", 1, 1, sizeof(double),
                    [&time_value](AtomicFileWriter& w) { w.write(&time_value, sizeof(double)); }});
  blocks.push_back(vec3_block(S::Point, "velocity", ps.vx, ps.vy, ps.vz, scratch));
  blocks.push_back(direct_block(S::Point, "pressure", ps.pressure));
  blocks.push_back(direct_block(S::Point, "number_density", ps.number_density));
  blocks.push_back(direct_block(S::Point, "material", ps.material));
  blocks.push_back({S::Point, "role", "UInt8", 1, n, n, [&ps, n](AtomicFileWriter& w) { w.write(ps.role.data(), n); }});
  blocks.push_back(direct_block(S::Point, "id", ps.id));
  blocks.push_back(direct_block(S::Point, "body", ps.body));
  for (const PointField& f : extra) {
    const std::span<const double> v = f.values;
    blocks.push_back({S::Point, f.name, "Float64", f.components, n, v.size() * sizeof(double),
                      [v](AtomicFileWriter& w) { w.write(v.data(), v.size_bytes()); }});
  }
  blocks.push_back(vec3_block(S::Points, "Points", ps.x, ps.y, ps.z, scratch));
  blocks.push_back(index_block("connectivity", n, 0));
  blocks.push_back(index_block("offsets", n, 1));
  blocks.push_back({S::Cells, "types", "UInt8", 1, n, n, [n](AtomicFileWriter& w) {
                      const std::vector<std::uint8_t> types(std::min(kChunk, n), kVtkVertex);
                      for (std::size_t begin = 0; begin < n; begin += kChunk) {
                        w.write(types.data(), std::min(kChunk, n - begin));
                      }
                    }});

  // Offsets are known before any data is written, so the XML header and the
  // binary payload go out in one sequential pass with no seeking back.
  std::uint64_t offset = 0;
  for (Block& b : blocks) {
    b.offset = offset;
    offset += sizeof(std::uint64_t) + b.bytes;
  }

  std::string xml;
  xml.reserve(4096);
  xml += "<?xml version=\"1.0\"?>\n";
  // version 1.0 is the first that knows header_type.
  xml += fmt::format(
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"{}\" header_type=\"UInt64\">\n", kByteOrder);
  xml += "  <UnstructuredGrid>\n    <FieldData>\n";
  for (const Block& b : blocks)
    if (b.section == S::Field) append_array_xml(xml, b, "      ");
  xml += "    </FieldData>\n";
  xml += fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n);
  xml += "      <PointData>\n";
  for (const Block& b : blocks)
    if (b.section == S::Point) append_array_xml(xml, b, "        ");
  xml += "      </PointData>\n      <Points>\n";
  for (const Block& b : blocks)
    if (b.section == S::Points) append_array_xml(xml, b, "        ");
  xml += "      </Points>\n      <Cells>\n";
  for (const Block& b : blocks)
    if (b.section == S::Cells) append_array_xml(xml, b, "        ");
  xml += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n";
  xml += "  <AppendedData encoding=\"raw\">\n   _";

  AtomicFileWriter w(path);
  w.write(xml);
  for (const Block& b : blocks) {
    const std::uint64_t bytes = b.bytes;
    w.write(&bytes, sizeof(bytes));
    const std::size_t before = w.bytes_written();
    b.emit(w);
    if (w.bytes_written() - before != b.bytes) {
      throw std::logic_error(fmt::format("write_vtu: array '{}' wrote {} bytes, declared {}", b.name,
                                         w.bytes_written() - before, b.bytes));
    }
  }
  w.write(std::string_view("\n  </AppendedData>\n</VTKFile>\n"));
  const std::size_t size = w.bytes_written();
  w.commit();
  return size;
}

}  // namespace mpsoil
