#pragma once
// Runs trials as child processes of this one: `mpsoil TEST BASE --set ...
// --out STUDY/trials/NNNN --quiet --threads T` (TEST: the lab test's
// command, e.g. uct), output captured in
// STUDY/trials/NNNN.log. A child dies with its parent (PR_SET_PDEATHSIG), so
// killing a study leaves no orphan runs behind to race a resumed one.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lab/trials/trial.hpp"

namespace mpsoil::trials {

struct TrialSetup {
  std::filesystem::path program;                  // the mpsoil executable
  const lab::LabTestInfo* test = nullptr;         // the lab test every trial runs
  std::optional<std::filesystem::path> scenario;  // the base test file; none: the test's built-in input
  std::vector<std::string> overrides;             // --set of the whole study, before each trial's own
  std::filesystem::path study_dir;
  double checkpoint_minutes = 10.0;  // of each trial (a trial of a killed study resumes from its last)
  std::vector<std::string> extra_args;  // the study's own --allow-large and --input-limit, for each trial
};

struct TrialJob {
  int index = 0;
  TrialRequest request;
  int threads = 1;
};

// The trial's folder relative to the study folder: "trials/0007".
std::string trial_dir_name(int index);
// The command line of a trial, for the log and for a person to rerun it.
std::vector<std::string> trial_command(const TrialSetup& setup, const TrialJob& job);

// Runs `jobs`, at most `parallel` at once, calling `finished` for each in the
// order they end, and `idle` about every 20 ms while waiting (MPI progress).
void run_trial_processes(const TrialSetup& setup, const std::vector<TrialJob>& jobs, int parallel,
                         const std::function<void(const TrialResult&)>& finished,
                         const std::function<void()>& idle = {});

// The path of the running executable (for the children).
std::filesystem::path current_executable();

}  // namespace mpsoil::trials
