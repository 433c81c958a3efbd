// Thin command-line front end; all work lives in the mpsoil library.
#include "app/cli.hpp"
#include "app/omp_wait_policy.hpp"

int main(int argc, char** argv) {
  mpsoil::app::prefer_passive_openmp_waits(argv);
  return mpsoil::app::run_cli(argc, argv);
}
