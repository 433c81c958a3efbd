// Fuzz target: the UCT loader (lab/uct/uct_spec: [uct] and the scenario
// sections it generates) from TOML text, with --set overrides
// (fuzz_input.hpp). An InputError is the expected answer to bad input; any
// other exception, a crash, a hang, a leak or UB is a bug.
#include "core/error.hpp"
#include "fuzz_input.hpp"
#include "lab/uct/uct_spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto input = mpsoil::fuzz::split_overrides(mpsoil::fuzz::as_text(data, size));
  try {
    (void)mpsoil::uct::load_uct_text(input.document, "/nonexistent/mpsoil-fuzz/uct.toml", input.overrides);
  } catch (const mpsoil::InputError&) {
  }
  return 0;
}
