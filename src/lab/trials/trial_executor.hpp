#pragma once
// Runs batches of trials for a study: reuses what the journal already has
// (resume), spreads the rest over the MPI ranks and, on each rank, over
// parallel trial processes, and appends every result to the journal as it
// arrives. Rank 0 calls run(); the other ranks call serve().
#include <functional>
#include <vector>

#include "lab/trials/journal.hpp"
#include "lab/trials/mpi_world.hpp"
#include "lab/trials/trial_process.hpp"

namespace mpsoil::trials {

struct ParallelOptions {
  int runs_at_once = 0;     // per rank; 0: as many as the batch has, up to the rank's cores
  int threads_per_run = 0;  // 0: the rank's cores shared among the runs at once
};

class TrialExecutor {
 public:
  TrialExecutor(TrialSetup setup, ParallelOptions parallel, Journal* journal, const MpiWorld& world);

  // Rank 0: the results of `batch`, in batch order.
  std::vector<TrialResult> run(const std::vector<TrialRequest>& batch);
  // Rank 0: lets the other ranks' serve() return.
  void stop_workers();
  // Ranks > 0: runs the jobs rank 0 sends until it stops them.
  void serve();

  int trials_run() const { return run_; }
  int trials_reused() const { return reused_; }
  // Called on rank 0 for every result, reused or new, as it is known.
  std::function<void(const TrialResult&, bool reused)> on_result;

 private:
  void run_local(const std::vector<TrialJob>& jobs, const std::function<void(const TrialResult&)>& finished,
                 const std::function<void()>& idle);
  int threads_for(std::size_t local_jobs) const;

  TrialSetup setup_;
  ParallelOptions parallel_;
  Journal* journal_;
  const MpiWorld& world_;
  int next_index_ = 1;
  int run_ = 0, reused_ = 0;
};

}  // namespace mpsoil::trials
