#pragma once
// The output folder of one run: who owns it, what it wrote, which run it is.
//
// A run folder carries a manifest, `.mpsoil-run`, a text file that is only
// ever appended to while the run lasts:
//   mpsoil-run 1
//   run_id 9c1f...            (128 random bits: the identity checkpoints carry)
//   command uct
//   started 2026-12-24T18:00:00Z
//   pid 4242
//   path run.json             (one line per file or folder the run created,
//   path frames               relative to the folder)
//   path frames/particles_000000.vtu
// Three promises rest on it:
//  * --force removes exactly the paths the manifest of the earlier run lists
//    (and the temporaries of atomic writes to them, `.NAME.tmp.PID.N`), and
//    nothing else: not the user's files, not a folder that a symlink points
//    into. A folder without a manifest that holds files with the names mpsoil
//    writes is refused, with or without --force; so are `/` and the home
//    folder.
//  * Only one run at a time writes into a folder: the manifest is held under
//    an exclusive flock(2) for the life of the run (released by the kernel if
//    the process dies), so a second run into the same --out is refused at
//    once instead of interleaving its rows with the first one's.
//  * A checkpoint carries the run_id; resuming refuses a checkpoint whose id
//    is not the folder's (copied from another run).
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <unordered_set>

namespace mpsoil {

inline constexpr std::string_view kRunManifestName = ".mpsoil-run";

class RunFolder {
 public:
  // Starts a new run in `dir` (created if missing). Throws InputError when
  // the folder is in use, holds results and `force` is false, holds
  // unmanifested results, or is `/` or the home folder with `force`.
  static std::unique_ptr<RunFolder> create(const std::filesystem::path& dir, std::string_view command, bool force);
  // Takes an existing run's folder back (to resume it): locks it and reads
  // its identity. Throws InputError when it has no manifest or is in use.
  static std::unique_ptr<RunFolder> reopen(const std::filesystem::path& dir);
  // Like reopen, but nullptr (and nothing locked) when `dir` has no manifest.
  static std::unique_ptr<RunFolder> reopen_if_present(const std::filesystem::path& dir);

  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  const std::string& run_id() const { return run_id_; }
  const std::string& command() const { return command_; }

  // Lists `path` (inside the folder) in the manifest, once. Thread-safe.
  void record(const std::filesystem::path& path);

 private:
  RunFolder(std::filesystem::path dir, std::filesystem::path given, int fd);
  void read_manifest();
  void start_new(std::string_view command);

  std::filesystem::path dir_;    // absolute, links resolved
  std::filesystem::path given_;  // absolute, as the user named it
  int fd_ = -1;                // the manifest, held under flock
  std::string run_id_, command_;
  std::mutex mutex_;
  std::unordered_set<std::string> recorded_;
};

// For every writer of output files: lists `path` in the manifest of this
// process's run folder when the path lies inside it; does nothing otherwise
// (a unit test writing to a temporary folder, a file outside the folder).
// Called before the file is created, so that a run killed while it writes
// still has it listed.
void record_output(const std::filesystem::path& path);

}  // namespace mpsoil
