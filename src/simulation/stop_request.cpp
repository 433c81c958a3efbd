#include "simulation/stop_request.hpp"

#include <atomic>
#include <csignal>

namespace mpsoil {

namespace {
std::atomic<int> g_signal{0};
struct sigaction g_old_int {
}, g_old_term{};

extern "C" void on_stop_signal(int sig) {
  g_signal.store(sig, std::memory_order_relaxed);
  // The next one of the same kind takes its default action: stop now.
  std::signal(sig, SIG_DFL);
}
}  // namespace

StopRequestGuard::StopRequestGuard() {
  g_signal.store(0);
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // a write(2) interrupted by the signal carries on
  sigaction(SIGINT, &sa, &g_old_int);
  sigaction(SIGTERM, &sa, &g_old_term);
}

StopRequestGuard::~StopRequestGuard() {
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
}

int stop_requested() { return g_signal.load(std::memory_order_relaxed); }
void request_stop(int signal) { g_signal.store(signal); }

}  // namespace mpsoil
