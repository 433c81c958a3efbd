#include "app/omp_wait_policy.hpp"

#include <unistd.h>

#include <cstdlib>

namespace mpsoil::app {

void prefer_passive_openmp_waits(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr) return;
  if (::setenv("OMP_WAIT_POLICY", "PASSIVE", 1) != 0) return;
  ::execv("/proc/self/exe", argv);
  // The exec failed (no /proc?): carry on with the runtime's own policy.
}

}  // namespace mpsoil::app
