#pragma once
// The checkpoints of one run: <out>/checkpoints/step_<NNNNNNNNNNNN>.ckpt,
// the newest K kept. A new checkpoint is complete on disk (atomic write)
// before any older one is removed, so a failed write — a full disk, a kill
// — never costs the last good checkpoint.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "state/checkpoint.hpp"

namespace mpsoil {

class CheckpointStore {
 public:
  // `keep` >= 1: how many checkpoints stay on disk.
  CheckpointStore(std::filesystem::path dir, int keep);

  // Writes the checkpoint of `state.step`, then removes the oldest beyond
  // `keep`. Returns its path. Throws RuntimeFailure (the older checkpoints
  // are then untouched).
  std::filesystem::path save(const CheckpointIdentity& id, const SimulationState& state,
                             const CheckpointSections& sections);

  // The checkpoint files in the folder, oldest first (by step).
  std::vector<std::filesystem::path> files() const;

  // The newest intact checkpoint. A damaged newer one (cut by a crash of
  // the machine, say) is skipped with a warning on stderr naming it.
  // Throws InputError when the folder holds no intact checkpoint.
  Checkpoint load_latest(std::filesystem::path* loaded_from = nullptr) const;

  // Removes every checkpoint and the folder, once a run has finished: a
  // finished run has nothing to continue.
  void remove_all() const;

  const std::filesystem::path& dir() const { return dir_; }

  static std::filesystem::path file_name(std::uint64_t step);

 private:
  // Removes the temporaries of checkpoint writes cut short (by a kill), of
  // other processes only when `keep_own`.
  void remove_stale_temporaries(bool keep_own) const;

  std::filesystem::path dir_;
  int keep_;
};

}  // namespace mpsoil
