#pragma once
// Error types shared by every module. The CLI maps them to exit codes:
// InputError -> 2 (bad usage or input), anything else -> 1 (runtime failure).
#include <stdexcept>
#include <cstdint>
#include <string>
#include <vector>

namespace mpsoil {

// Where in an input file something was found. line/column are 1-based;
// 0 means "not known" (e.g. a value given with --set on the command line).
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;

  std::string str() const;  // "file:line:column", or "file", or "<command line>"
};

// A problem with what the user gave us: a scenario file, a --set override,
// a command-line flag. The message is complete and meant for a person.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
  InputError(const SourceLocation& where, const std::string& message);
};

// A failure while running a valid input (I/O error, numerical fault, ...).
class RuntimeFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The numerics of a valid run broke down: non-finite values, particles that
// left the domain, a linear solve that did not converge, a step size below
// its minimum. The message names step, time and cause; `particle_ids` are
// the particles involved (empty when the fault is global, e.g. a solve).
class NumericalFault : public RuntimeFailure {
 public:
  explicit NumericalFault(const std::string& message, std::vector<std::uint32_t> ids = {})
      : RuntimeFailure(message), particle_ids(std::move(ids)) {}
  std::vector<std::uint32_t> particle_ids;
};

// Process exit codes, documented in the README.
enum ExitCode : int {
  kExitSuccess = 0,
  kExitRuntimeFailure = 1,
  kExitBadInput = 2,
  kExitCollapsed = 3,  // a UCT whose specimen collapsed (a result, not a crash)
  kExitNotConverged = 4,  // a calibration that ended without reaching its target
  kExitNumericalFault = 5,  // a run stopped by a numerical fault (output up to it kept)
};

}  // namespace mpsoil
