#pragma once
// What `mpsoil calibrate` and `mpsoil sweep` share: the study folder, its
// journal, the trial executor, progress lines, and the MPI rule that an
// error on one rank ends all of them.
#include <functional>
#include <memory>
#include <string>

#include "app/commands.hpp"
#include "lab/trials/study_input.hpp"
#include "lab/trials/trial_executor.hpp"
#include "output/run_folder.hpp"

namespace mpsoil::app {

struct Study {
  std::filesystem::path dir;
  std::unique_ptr<RunFolder> folder;         // rank 0 only: the lock and manifest of the study folder
  std::unique_ptr<trials::Journal> journal;  // rank 0 only
  std::unique_ptr<trials::TrialExecutor> executor;
};

// Opens the study folder and its journal (rank 0) and makes the executor.
Study open_study(const StudyOptions& options, const trials::StudyInput& input, const trials::MpiWorld& world);

// The progress line of one finished trial: "trial 3 (from the journal):
// <what> -> q_u = 60.08 kPa<after_first>, eps_f = 15.00 %, E50 = 9.8 MPa,
// completed, 16.1 s": the test's results that the trial gave.
void print_trial_line(const lab::LabTestInfo& test, const trials::TrialResult& r, bool reused,
                      const std::string& what, const std::string& after_first = "");

// Runs `body`; under MPI an exception on any rank ends every rank with the
// code the CLI would give it (so no rank waits forever for a dead leader).
int run_study(const std::function<int()>& body);

}  // namespace mpsoil::app
