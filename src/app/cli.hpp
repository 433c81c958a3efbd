#pragma once
namespace mpsoil::app {
// Parses the command line and runs the chosen sub-command; returns the
// process exit code (see core/error.hpp).
int run_cli(int argc, char** argv);
}  // namespace mpsoil::app
