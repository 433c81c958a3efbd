#include "app/run_setup.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <system_error>

#include "core/error.hpp"
#include "core/thread_placement.hpp"

namespace mpsoil::app {

void set_up_threads(int cli_threads, int scenario_threads) {
  const int threads = cli_threads > 0 ? cli_threads : scenario_threads;
  if (threads > 0) omp_set_num_threads(threads);
  place_threads();
}

}  // namespace mpsoil::app
