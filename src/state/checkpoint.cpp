#include "state/checkpoint.hpp"

#include <fmt/format.h>

#include <cstring>

#include "core/error.hpp"
#include "output/atomic_file.hpp"
#include "state/byte_stream.hpp"

namespace mpsoil {

namespace {

constexpr char kMagic[8] = {'M', 'P', 'S', 'O', 'I', 'L', 'C', 'K'};
constexpr std::size_t kHeaderBytes = sizeof kMagic + sizeof(std::uint32_t) + 2 * sizeof(std::uint64_t);

std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

void encode_particles(ByteWriter& w, const ParticleSet& ps) {
  w.value<std::int32_t>(ps.dimension());
  w.value<std::uint64_t>(ps.size());
  ps.for_each_field([&](const auto& field) { w.vector(field); });
}

ParticleSet decode_particles(ByteReader& r) {
  const auto dimension = r.value<std::int32_t>();
  if (dimension != 2 && dimension != 3)
    throw ByteStreamError(fmt::format("dimension {} is not 2 or 3", dimension));
  ParticleSet ps(dimension);
  const auto n = r.value<std::uint64_t>();
  ps.for_each_field([&](auto& field) {
    using T = typename std::decay_t<decltype(field)>::value_type;
    field = r.vector<T>();
    if (field.size() != n) throw ByteStreamError("a particle field has the wrong length");
  });
  return ps;
}

}  // namespace

std::string encode_checkpoint(const CheckpointIdentity& id, const SimulationState& s,
                              const CheckpointSections& sections) {
  ByteWriter w;
  w.string(id.run_id);
  w.string(id.fingerprint);
  w.string(id.input);
  encode_particles(w, s.particles);
  w.value(s.time);
  w.value(s.step);
  w.value(s.dt);
  w.vector(s.body_displacement);
  w.value(s.last_max_accel);
  w.value(s.last_pressure_accel);
  w.value(s.frames_written);
  w.value(s.next_frame_time);
  w.value(s.log_rows);
  w.value(s.next_id);
  w.vector(s.inlets);
  w.vector(s.outlets);
  w.value<std::uint64_t>(sections.size());
  for (const auto& [name, bytes] : sections) {
    w.string(name);
    w.string(bytes);
  }
  const std::string payload = w.take();
  ByteWriter head;
  std::string out(kMagic, sizeof kMagic);
  head.value(kCheckpointVersion);
  head.value<std::uint64_t>(payload.size());
  head.value(fnv1a(payload));
  out += head.bytes();
  out += payload;
  return out;
}

Checkpoint decode_checkpoint(std::string_view bytes, const std::string& source) {
  auto damaged = [&](const std::string& why) {
    return RuntimeFailure(fmt::format("{}: not a usable checkpoint: {}", source, why));
  };
  if (bytes.size() < kHeaderBytes || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw damaged("it does not start like an mpsoil checkpoint");
  ByteReader head(bytes.substr(sizeof kMagic, kHeaderBytes - sizeof kMagic));
  const auto version = head.value<std::uint32_t>();
  const auto size = head.value<std::uint64_t>();
  const auto hash = head.value<std::uint64_t>();
  if (version != kCheckpointVersion)
    throw damaged(
        fmt::format("format version {}, this program reads version {}", version, kCheckpointVersion));
  const std::string_view payload = bytes.substr(kHeaderBytes);
  if (payload.size() != size)
    throw damaged(
        fmt::format("{} bytes of data where the header says {} (cut short?)", payload.size(), size));
  if (fnv1a(payload) != hash) throw damaged("its checksum does not match (the file is damaged)");
  try {
    ByteReader r(payload);
    std::string run_id = r.string();
    std::string fingerprint = r.string();
    std::string input = r.string();
    ParticleSet particles = decode_particles(r);
    Checkpoint c(particles.dimension());
    c.identity.run_id = std::move(run_id);
    c.identity.fingerprint = std::move(fingerprint);
    c.identity.input = std::move(input);
    SimulationState& s = c.state;
    s.particles = std::move(particles);
    s.time = r.value<double>();
    s.step = r.value<std::uint64_t>();
    s.dt = r.value<double>();
    s.body_displacement = r.vector<Vec3>();
    s.last_max_accel = r.value<double>();
    s.last_pressure_accel = r.value<double>();
    s.frames_written = r.value<std::uint64_t>();
    s.next_frame_time = r.value<double>();
    s.log_rows = r.value<std::uint64_t>();
    s.next_id = r.value<std::uint32_t>();
    s.inlets = r.vector<InletState>();
    s.outlets = r.vector<OutletState>();
    const auto sections = r.value<std::uint64_t>();
    for (std::uint64_t k = 0; k < sections; ++k) {
      std::string name = r.string();
      c.sections[name] = r.string();
    }
    if (!r.at_end()) throw ByteStreamError("data left over after the last section");
    return c;
  } catch (const ByteStreamError& e) {
    throw damaged(e.what());
  }
}

void write_checkpoint(const std::filesystem::path& path, const CheckpointIdentity& id,
                      const SimulationState& state, const CheckpointSections& sections) {
  write_file_atomic(path, encode_checkpoint(id, state, sections));
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  return decode_checkpoint(read_file(path), path.string());
}

}  // namespace mpsoil
