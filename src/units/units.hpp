#pragma once
// Physical quantities with units. Scenario values may be plain numbers (SI)
// or strings such as "3 mm", "60 kPa", "17000 Pa*s", "1 %/min", "20 min";
// they are converted to SI once, at load, and checked against the dimension
// the parameter expects.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace mpsoil::units {

// Exponents of the SI base units metre, kilogram and second. Nothing in
// mpsoil needs temperature, current or amount of substance.
struct Dimension {
  std::int8_t length = 0;
  std::int8_t mass = 0;
  std::int8_t time = 0;

  friend bool operator==(const Dimension&, const Dimension&) = default;
  Dimension operator*(const Dimension& o) const;
  Dimension operator/(const Dimension& o) const;
  Dimension pow(int e) const;
};

inline constexpr Dimension kDimensionless{0, 0, 0};
inline constexpr Dimension kLength{1, 0, 0};
inline constexpr Dimension kTime{0, 0, 1};
inline constexpr Dimension kMass{0, 1, 0};
inline constexpr Dimension kVelocity{1, 0, -1};
inline constexpr Dimension kAcceleration{1, 0, -2};
inline constexpr Dimension kRate{0, 0, -1};  // strain rate, shear rate, frequency
inline constexpr Dimension kDensity{-3, 1, 0};
inline constexpr Dimension kPressure{-1, 1, -2};  // also stress
inline constexpr Dimension kViscosity{-1, 1, -1};
inline constexpr Dimension kKinematicViscosity{2, 0, -1};
inline constexpr Dimension kForce{1, 1, -2};
inline constexpr Dimension kSurfaceTension{0, 1, -2};

// The SI unit a dimension is reported in: "m", "Pa", "Pa*s", "1/s", ...
std::string si_unit(const Dimension& d);
// A word for the dimension ("length", "pressure", ...) or its SI unit.
std::string describe(const Dimension& d);

struct Quantity {
  double value = 0.0;  // in SI units
  Dimension dimension;
};

// Thrown for text that is not a valid quantity; the message says what is
// wrong (unknown unit, malformed number, ...) but not where: the caller adds
// file, line and key.
class UnitError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Parses "<number> [unit expression]". A unit expression is a product of
// units joined by '*', '.', '·' or a space, divided by '/', each with an
// optional integer power ("m^3", "s^-2", "m3" is not accepted); it may start
// with "1/" ("0.5 1/s", as si_unit writes a rate). Examples:
// "3 mm", "1.0e-3 Pa*s", "1600 kg/m^3", "9.81 m/s^2", "1 %/min".
// A number that is not finite, or not finite once converted to SI, is an
// error, and so is a unit whose powers of m, kg or s add up beyond 12.
Quantity parse_quantity(std::string_view text);

// Parses text and converts it to SI, requiring the given dimension.
// A dimensionless parameter also accepts "%" (0.01).
double parse_as(std::string_view text, const Dimension& expected);

// The list of unit symbols the parser knows, for error messages and docs.
std::string known_units();

}  // namespace mpsoil::units
