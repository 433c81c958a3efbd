#include "app/cli.hpp"

#include <cstdio>

namespace mpsoil::app {
int run_cli(int, char**) {
  std::puts("mpsoil");
  return 0;
}
}  // namespace mpsoil::app
