// Thin command-line front end; all work lives in the mpsoil library.
#include "app/cli.hpp"

int main(int argc, char** argv) { return mpsoil::app::run_cli(argc, argv); }
