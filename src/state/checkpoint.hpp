#pragma once
// A checkpoint: the SimulationState, the identity of the run it belongs to,
// and named sections of the layers above the time loop (the UCT's
// measurements), in one checksummed binary file.
//
// File layout (little-endian, as the machine writes it):
//   8 bytes  magic "MPSOILCK"
//   u32      format version (kCheckpointVersion)
//   u64      payload size in bytes
//   u64      FNV-1a 64 hash of the payload
//   payload  fingerprint, input, state, sections (see checkpoint.cpp)
// A file whose magic, version, size or hash does not match is refused as
// damaged: it is never half-read into a run.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include "state/simulation_state.hpp"

namespace mpsoil {

// 2: particles carry inlet_buffer; the state carries next_id and the
// inlet and outlet tallies. 3: the state carries last_pressure_accel.
// 4: the identity carries the run id of the folder it was written in.
// 5: particles carry the stress memory (deviatoric_stress, plastic_strain,
// elastic_ratio) of the elasto-viscoplastic soils.
inline constexpr std::uint32_t kCheckpointVersion = 5;

// Which run a checkpoint belongs to.
struct CheckpointIdentity {
  // The run (output/run_folder): a checkpoint resumes only the run, and so
  // the folder, it was written by; one copied from elsewhere is refused.
  std::string run_id;
  // The resolved scenario (JSON text) of the run: resuming is refused when
  // the input now resolves to something else.
  std::string fingerprint;
  // How the run was started (JSON text, the app's business): lets
  // `--resume DIR` run again without naming the input.
  std::string input;
};

// Named state of the layers above the time loop, as bytes they encode.
using CheckpointSections = std::map<std::string, std::string>;

struct Checkpoint {
  explicit Checkpoint(int dimension) : state(dimension) {}
  CheckpointIdentity identity;
  SimulationState state;
  CheckpointSections sections;
};

// The encoded file contents, and back. decode throws RuntimeFailure naming
// `source` when the bytes are not an intact checkpoint.
std::string encode_checkpoint(const CheckpointIdentity& id, const SimulationState& state,
                              const CheckpointSections& sections);
Checkpoint decode_checkpoint(std::string_view bytes, const std::string& source);

// Writes atomically (temporary file, fsync, rename): a failed write leaves
// whatever was at `path` before. Throws RuntimeFailure.
void write_checkpoint(const std::filesystem::path& path, const CheckpointIdentity& id,
                      const SimulationState& state, const CheckpointSections& sections);
Checkpoint read_checkpoint(const std::filesystem::path& path);

}  // namespace mpsoil
