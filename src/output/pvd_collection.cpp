#include "output/pvd_collection.hpp"

#include <bit>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>

#include "core/error.hpp"
#include "output/atomic_file.hpp"
#include "output/xml_util.hpp"

namespace mpsoil {

namespace {

constexpr const char* kByteOrder = std::endian::native == std::endian::big ? "BigEndian" : "LittleEndian";

std::string check_message(const std::vector<PvdCollection::Entry>& entries) {
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    if (!std::isfinite(e.time)) return fmt::format("entry {} has a non-finite time {}", i, e.time);
    if (e.file.empty()) return fmt::format("entry {} (time {}) has an empty file name", i, e.time);
    if (i > 0 && !(e.time > entries[i - 1].time)) {
      return fmt::format("times must increase strictly, but entry {} has time {} after {}", i, e.time,
                         entries[i - 1].time);
    }
  }
  return {};
}

}  // namespace

PvdCollection::PvdCollection(std::filesystem::path pvd_path) : path_(std::move(pvd_path)) {}

PvdCollection::PvdCollection(std::filesystem::path pvd_path, std::vector<Entry> entries)
    : path_(std::move(pvd_path)), entries_(std::move(entries)) {
  check(entries_);
}

void PvdCollection::check(const std::vector<Entry>& entries) {
  if (auto msg = check_message(entries); !msg.empty()) throw std::invalid_argument(fmt::format("PvdCollection: {}", msg));
}

PvdCollection PvdCollection::load(const std::filesystem::path& pvd_path) {
  const std::string text = read_file(pvd_path);
  auto bad = [&](std::string_view why) {
    return RuntimeFailure(fmt::format("cannot read ParaView collection '{}': {}", pvd_path.string(), why));
  };

  // Only two elements matter: VTKFile (must be a Collection) and DataSet.
  // Each is read as a start tag up to its '>'; comments are skipped so a
  // commented-out DataSet is not picked up.
  std::vector<Entry> entries;
  bool saw_collection = false;
  std::size_t pos = 0;
  while ((pos = text.find('<', pos)) != std::string::npos) {
    if (text.compare(pos, 4, "<!--") == 0) {
      const std::size_t end = text.find("-->", pos + 4);
      if (end == std::string::npos) throw bad("unterminated comment");
      pos = end + 3;
      continue;
    }
    const std::size_t end = text.find('>', pos);
    if (end == std::string::npos) throw bad("unterminated tag");
    const std::string_view tag(text.data() + pos + 1, end - pos - 1);
    pos = end + 1;
    const std::size_t name_end = tag.find_first_of(" \t\r\n/");
    const std::string_view name = tag.substr(0, name_end);
    if (name != "VTKFile" && name != "DataSet") continue;
    const auto attrs =
        parse_xml_attributes(name_end == std::string_view::npos ? std::string_view{} : tag.substr(name_end));
    if (!attrs) throw bad(fmt::format("malformed attributes in <{}>", name));
    if (name == "VTKFile") {
      const auto type = attrs->find("type");
      if (type == attrs->end() || type->second != "Collection") throw bad("not a VTKFile of type \"Collection\"");
      saw_collection = true;
      continue;
    }
    const auto ts = attrs->find("timestep");
    const auto file = attrs->find("file");
    if (ts == attrs->end() || file == attrs->end()) throw bad("a DataSet lacks the timestep or file attribute");
    // from_chars: locale-independent, and exact for the shortest round-trip
    // text we write.
    double t = 0.0;
    const std::string_view tv = ts->second;
    const auto [p, ec] = std::from_chars(tv.data(), tv.data() + tv.size(), t);
    if (ec != std::errc{} || p != tv.data() + tv.size()) throw bad(fmt::format("bad timestep \"{}\"", tv));
    entries.push_back({t, file->second});
  }
  if (!saw_collection) throw bad("no <VTKFile type=\"Collection\"> element");
  if (auto msg = check_message(entries); !msg.empty()) throw bad(msg);
  return PvdCollection(pvd_path, std::move(entries));
}

void PvdCollection::add(double time, std::string file) {
  std::vector<Entry> next = entries_;
  next.push_back({time, std::move(file)});
  check(next);
  // Write first, then adopt: on failure the in-memory list still matches
  // what is on disk.
  PvdCollection(path_, next).write();
  entries_ = std::move(next);
}

std::size_t PvdCollection::discard_from(double time) {
  std::size_t keep = 0;
  while (keep < entries_.size() && entries_[keep].time < time) ++keep;
  const std::size_t removed = entries_.size() - keep;
  entries_.resize(keep);
  return removed;
}

void PvdCollection::set_entries(std::vector<Entry> entries) {
  check(entries);
  entries_ = std::move(entries);
}

std::string PvdCollection::to_xml() const {
  std::string xml;
  xml.reserve(160 + 96 * entries_.size());
  xml += "<?xml version=\"1.0\"?>\n";
  xml += fmt::format("<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"{}\">\n", kByteOrder);
  xml += "  <Collection>\n";
  for (const Entry& e : entries_) {
    // fmt's "{}" for double is the shortest text that parses back to the
    // same value, so the times survive a load() bit for bit.
    xml += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n", e.time,
                       xml_escape(e.file));
  }
  xml += "  </Collection>\n</VTKFile>\n";
  return xml;
}

void PvdCollection::write() const { write_file_atomic(path_, to_xml()); }

}  // namespace mpsoil
