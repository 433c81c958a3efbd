#pragma once
// Checkpoints seen from the command line: what a new run writes into its
// checkpoints to be resumable, and how `--resume DIR` finds the input and
// the state to continue.
#include <filesystem>
#include <optional>
#include <string>

#include "app/commands.hpp"
#include "output/run_folder.hpp"
#include "simulation/checkpointing.hpp"
#include "state/checkpoint.hpp"

namespace mpsoil::app {

// The checkpoint policy (opt's checkpoint flags) of a run of `command`
// ("run" or "uct") from `input`, resolving to `sc`, in `folder`.
CheckpointPolicy checkpoint_policy(const RunOptions& opt, const ScenarioInput& input,
                                   const std::string& command, const Scenario& sc, const RunFolder& folder);

struct ResumePoint {
  std::filesystem::path dir;   // the run's output folder
  std::unique_ptr<RunFolder> folder;  // held (locked) from the moment it is read
  std::filesystem::path file;  // the checkpoint loaded
  Checkpoint checkpoint{3};
  std::string command;  // "run" or "uct": what wrote it
  // The input as stored, with the --set values of this call added; or the
  // input named on this command line when it names a file.
  ScenarioInput input;
  std::optional<std::string> stored_text;  // the stored file text, when `input` is the stored one
};

// Loads the newest intact checkpoint of `opt.resume_dir`. Refuses --force,
// an --out that names another folder, a folder in use and a checkpoint of
// another run (its run id is not the folder's).
ResumePoint load_resume_point(const RunOptions& opt);

// With --resume-or-start: the newest intact checkpoint of a `command` run
// in `dir` when it was written for this very scenario (fingerprint) by the
// run of that folder (run id); none otherwise, and the run starts anew.
std::optional<ResumePoint> matching_resume_point(const std::filesystem::path& dir, const std::string& command,
                                                 const Scenario& sc, const ScenarioInput& input);

// Checks the scenario against the checkpoint's (InputError listing the
// differences) and notes the resumption in run.json.
void accept_resume(const ResumePoint& rp, const Scenario& sc);

// The message and exit code of a run stopped by `signal`.
int report_interrupted(const std::string& command, const std::filesystem::path& out, int signal,
                       const std::filesystem::path& checkpoint);

}  // namespace mpsoil::app
