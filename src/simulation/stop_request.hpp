#pragma once
// SIGINT / SIGTERM as a request to stop at the end of the current step: the
// time loop then writes a checkpoint and returns, so Ctrl-C or a batch
// system's SIGTERM loses no work. A second signal ends the process at once
// (the default action), for a run that must go now.
namespace mpsoil {

// Installs the handlers for the lifetime of the guard and restores the
// previous ones after.
class StopRequestGuard {
 public:
  StopRequestGuard();
  ~StopRequestGuard();
  StopRequestGuard(const StopRequestGuard&) = delete;
  StopRequestGuard& operator=(const StopRequestGuard&) = delete;
};

// The signal that asked to stop (SIGINT or SIGTERM), or 0.
int stop_requested();
// For tests: as if `signal` had arrived (0 clears the request).
void request_stop(int signal);

}  // namespace mpsoil
