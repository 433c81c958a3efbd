// Fuzz target: unit strings (units::parse_quantity, units::parse_as).
// A UnitError is the expected answer to bad text; anything else that
// escapes, a crash, UB or a non-finite value accepted as a quantity is a bug.
#include <cmath>
#include <cstdlib>

#include "fuzz_input.hpp"
#include "units/units.hpp"

namespace u = mpsoil::units;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = mpsoil::fuzz::as_text(data, size);
  try {
    const u::Quantity q = u::parse_quantity(text);
    if (!std::isfinite(q.value)) std::abort();  // parse_quantity promises a finite SI value
    (void)u::describe(q.dimension);
    (void)u::si_unit(q.dimension);
    // parse_as must agree with parse_quantity on the dimension it found.
    if (u::parse_as(text, q.dimension) != q.value) std::abort();
  } catch (const u::UnitError&) {
  }
  for (const u::Dimension& d : {u::kLength, u::kPressure, u::kViscosity, u::kDimensionless, u::kRate}) {
    try {
      const double v = u::parse_as(text, d);
      if (!std::isfinite(v)) std::abort();
    } catch (const u::UnitError&) {
    }
  }
  return 0;
}
