// Fuzz target: the scenario loader from TOML text, with --set overrides
// (fuzz_input.hpp), as `mpsoil check` runs it up to the particles. The file
// is given a path in a folder that does not exist, so a mesh body's relative
// file is not found. An InputError is the expected answer to bad input;
// any other exception, a crash, a hang, a leak or UB is a bug.
#include "core/error.hpp"
#include "fuzz_input.hpp"
#include "scenario/loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto input = mpsoil::fuzz::split_overrides(mpsoil::fuzz::as_text(data, size));
  try {
    (void)mpsoil::load_scenario_text(input.document, "/nonexistent/mpsoil-fuzz/scenario.toml",
                                     input.overrides);
  } catch (const mpsoil::InputError&) {
  }
  return 0;
}
