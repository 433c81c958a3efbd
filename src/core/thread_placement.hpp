#pragma once
// Where the OpenMP threads of a run execute. A step passes some 200
// parallel regions and barriers; when the kernel moves a thread to the
// other core mid-step (it does on the 2-core VM this project is measured
// on), the core it left idles and the caches it filled are lost: the 2-D
// dam break ran faster pinned, by most when the VM was slow
// (scripts/bench-run.sh --dam-break-2d with and without OMP_PROC_BIND=true;
// figures in docs/PERFORMANCE.md).
// A run that has the machine to itself therefore
// pins thread t to the t-th core it may use.
#include <string>

namespace mpsoil {

struct ThreadPlacement {
  bool pinned = false;
  std::string reason;  // why, or why not, for run.json and the log
};

// Pins the threads of the OpenMP pool one to a core when the process may
// use exactly as many cores as it runs threads (two or more), and neither
// OMP_PROC_BIND, OMP_PLACES nor GOMP_CPU_AFFINITY is set (then the runtime
// places them as asked). With fewer threads than cores (the trials of a
// sweep or calibration run side by side, or --threads below the core
// count) nothing is pinned: the kernel balances the processes. Call after
// omp_set_num_threads and before the first parallel region of the run.
ThreadPlacement place_threads();

// What the last place_threads() of this process did (the threads are the
// process's); "not placed" before any call.
const ThreadPlacement& thread_placement();

}  // namespace mpsoil
