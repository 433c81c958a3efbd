// Property tests of unit parsing (units/units.hpp): round trips, prefix and
// unit equivalences, random unit expressions against an independent table,
// and rejects. Random values come from a fixed-seed engine, turned into
// doubles from its raw bits, so every run (and every platform) tests the
// same cases.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "params/param_spec.hpp"
#include "params/toml_parse.hpp"
#include "units/units.hpp"

using namespace mpsoil::units;

namespace {

constexpr std::uint64_t kSeed = 20240607;

const std::vector<Dimension>& named_dimensions() {
  static const std::vector<Dimension> d = {
      kDimensionless,      kLength, kTime,          kMass,     kVelocity,
      kAcceleration,       kRate,   kDensity,       kPressure, kViscosity,
      kKinematicViscosity, kForce,  kSurfaceTension};
  return d;
}

// A finite double with a random sign, a random 52-bit mantissa and a decimal
// exponent in [lo, hi], from the engine's raw bits only.
double random_value(std::mt19937_64& rng, int lo = -30, int hi = 30) {
  const std::uint64_t bits = rng();
  const double mantissa = 1.0 + static_cast<double>(bits >> 12) * 0x1p-52;  // [1, 2)
  const int e10 = lo + static_cast<int>(rng() % static_cast<std::uint64_t>(hi - lo + 1));
  const double v = mantissa * std::pow(10.0, e10);
  return (bits & 1) ? -v : v;
}

// How many doubles lie between a and b (0: the same value).
std::uint64_t ulp_distance(double a, double b) {
  if (a == b) return 0;
  if (std::signbit(a) != std::signbit(b)) return std::numeric_limits<std::uint64_t>::max();
  const auto ia = std::bit_cast<std::int64_t>(std::abs(a)), ib = std::bit_cast<std::int64_t>(std::abs(b));
  return static_cast<std::uint64_t>(ia > ib ? ia - ib : ib - ia);
}

std::string what_of(std::string_view text, const Dimension& expected) {
  try {
    parse_as(text, expected);
  } catch (const UnitError& e) {
    return e.what();
  }
  return {};
}

}  // namespace

// The shortest text that gives the value back ("{}") and 17 significant
// digits both parse to exactly the value in its SI unit, for every dimension
// a parameter can have: the SI units convert with a factor of exactly 1.
TEST(UnitsProperties, SiTextRoundTripsExactly) {
  std::mt19937_64 rng(kSeed);
  for (const Dimension& d : named_dimensions()) {
    const std::string unit = d == kDimensionless ? "" : " " + si_unit(d);
    for (int k = 0; k < 500; ++k) {
      const double v = random_value(rng);
      for (const std::string& text : {fmt::format("{}{}", v, unit), fmt::format("{:.17g}{}", v, unit)}) {
        const Quantity q = parse_quantity(text);
        EXPECT_EQ(q.value, v) << text;
        EXPECT_EQ(q.dimension, d) << text;
        EXPECT_EQ(parse_as(text, d), v) << text;
      }
    }
  }
}

// What messages and `mpsoil check` print (params::format_value, 6 digits and
// the SI unit) reads back as the same quantity to those digits.
TEST(UnitsProperties, FormattedParameterValuesParseBack) {
  std::mt19937_64 rng(kSeed + 1);
  for (const Dimension& d : named_dimensions()) {
    const auto spec = mpsoil::params::real("x", d, std::nullopt, {}, "");
    for (int k = 0; k < 200; ++k) {
      const double v = random_value(rng);
      const std::string text = mpsoil::params::format_value(spec, mpsoil::params::Value{v});
      double back = 0.0;
      ASSERT_NO_THROW(back = parse_as(text, d)) << "'" << text << "' does not parse as " << describe(d);
      EXPECT_NEAR(back, v, 6e-6 * std::abs(v)) << text;
    }
  }
}

// Spaces around the text and a leading '+' change nothing.
TEST(UnitsProperties, BlanksAndPlusSignChangeNothing) {
  std::mt19937_64 rng(kSeed + 2);
  for (int k = 0; k < 500; ++k) {
    const double v = std::abs(random_value(rng));
    const double ref = parse_as(fmt::format("{} kPa", v), kPressure);
    EXPECT_EQ(parse_as(fmt::format("  +{}   kPa\t", v), kPressure), ref);
    EXPECT_EQ(parse_as(fmt::format("{}kPa", v), kPressure), ref);
    EXPECT_EQ(parse_as(fmt::format("\t{} kPa \n", v), kPressure), ref);
  }
}

// A prefixed unit is its prefix's factor times the bare unit: "1 km" is
// 1000 "m", "x mPa" is x/1000 "Pa", for every prefix on every unit that
// takes one (two roundings apart at most: 2 ulp).
TEST(UnitsProperties, PrefixesScaleTheUnit) {
  struct P {
    const char* symbol;
    double factor;
  };
  const P prefixes[] = {{"G", 1e9},  {"M", 1e6},  {"k", 1e3},         {"c", 1e-2},
                        {"m", 1e-3}, {"u", 1e-6}, {"\xC2\xB5", 1e-6}, {"n", 1e-9}};
  const char* units[] = {"m", "g", "s", "Pa", "N", "Hz", "L"};
  std::mt19937_64 rng(kSeed + 3);
  for (const char* u : units) {
    const Quantity one = parse_quantity(fmt::format("1 {}", u));
    for (const P& p : prefixes) {
      const Quantity scaled = parse_quantity(fmt::format("1 {}{}", p.symbol, u));
      EXPECT_EQ(scaled.dimension, one.dimension) << p.symbol << u;
      EXPECT_LE(ulp_distance(scaled.value, p.factor * one.value), 2u) << p.symbol << u;
      for (int k = 0; k < 50; ++k) {
        const double x = random_value(rng, -20, 20);
        const double got = parse_quantity(fmt::format("{} {}{}", x, p.symbol, u)).value;
        EXPECT_LE(ulp_distance(got, x * p.factor * one.value), 2u) << x << " " << p.symbol << u;
      }
    }
  }
  // The exact cases the README and the scenario files rely on.
  EXPECT_EQ(parse_as("1 km", kLength), 1000.0);
  EXPECT_EQ(parse_as("1 km", kLength), parse_as("1000 m", kLength));
  EXPECT_EQ(parse_as("3 mm", kLength), 0.003);
  EXPECT_EQ(parse_as("60 kPa", kPressure), 60000.0);
  EXPECT_EQ(parse_as("1 kg", kMass), 1.0);
}

// Units that are spelled differently but are the same quantity.
TEST(UnitsProperties, EquivalentSpellingsAgree) {
  const std::vector<std::vector<std::string>> same = {
      {"Pa*s", "Pa s", "Pa.s", "Pa\xC2\xB7s", "N*s/m^2", "kg/m/s", "kg*m^-1*s^-1"},
      {"kPa", "kN/m^2", "kN*m^-2"},
      {"1/s", "Hz", "s^-1", "/s", "1 / s"},
      {"m/s^2", "m*s^-2", "N/kg"},
      {"kg/m^3", "kg*m^-3", "g/L"},
      {"m^2/s", "m^2*s^-1", "m*m/s"},
      {"N", "kg*m/s^2", "kg m s^-2"},
      {"N/m", "kg/s^2", "Pa*m"},
      {"cP", "mPa*s"},
      {"mL", "cm^3"},
  };
  std::mt19937_64 rng(kSeed + 4);
  for (const auto& group : same) {
    for (int k = 0; k < 50; ++k) {
      const double x = random_value(rng, -10, 10);
      const Quantity ref = parse_quantity(fmt::format("{} {}", x, group[0]));
      for (const auto& u : group) {
        const Quantity q = parse_quantity(fmt::format("{} {}", x, u));
        EXPECT_EQ(q.dimension, ref.dimension) << u << " vs " << group[0];
        EXPECT_LE(ulp_distance(q.value, ref.value), 4u) << x << " " << u << " vs " << group[0];
      }
    }
  }
  EXPECT_EQ(parse_as("20 min", kTime), 1200.0);
  EXPECT_EQ(parse_as("1 h", kTime), 3600.0);
  EXPECT_EQ(parse_as("2 bar", kPressure), 2e5);
  EXPECT_EQ(parse_as("3 t", kMass), 3000.0);
  EXPECT_DOUBLE_EQ(parse_as("1 %/min", kRate), 0.01 / 60.0);
}

// Random products of units with powers, joined by every separator the parser
// knows, against a table of the units' factors and dimensions kept here.
TEST(UnitsProperties, RandomUnitExpressionsMatchTheTable) {
  struct U {
    const char* symbol;
    double factor;
    Dimension dim;
  };
  const U table[] = {
      {"m", 1.0, kLength},         {"mm", 1e-3, kLength},
      {"km", 1e3, kLength},        {"g", 1e-3, kMass},
      {"kg", 1.0, kMass},          {"t", 1e3, kMass},
      {"s", 1.0, kTime},           {"min", 60.0, kTime},
      {"h", 3600.0, kTime},        {"ms", 1e-3, kTime},
      {"Pa", 1.0, kPressure},      {"kPa", 1e3, kPressure},
      {"bar", 1e5, kPressure},     {"N", 1.0, kForce},
      {"Hz", 1.0, kRate},          {"L", 1e-3, Dimension{3, 0, 0}},
      {"%", 0.01, kDimensionless}, {"cP", 1e-3, kViscosity},
      {"P", 0.1, kViscosity},
  };
  const char* joins[] = {"*", " ", ".", "\xC2\xB7", " * "};
  std::mt19937_64 rng(kSeed + 5);
  for (int k = 0; k < 3000; ++k) {
    const double x = random_value(rng, -5, 5);
    std::string text = fmt::format("{} ", x);
    double factor = 1.0;
    Dimension dim = kDimensionless;
    bool too_high = false;  // a power of m, kg or s beyond 12 on the way
    const int n = 1 + static_cast<int>(rng() % 3);
    for (int f = 0; f < n; ++f) {
      const U& u = table[rng() % std::size(table)];
      int power = 1 + static_cast<int>(rng() % 3);
      if (rng() % 2) power = -power;
      const bool divide = f > 0 && rng() % 3 == 0;  // "a/b^p" divides by b^p
      if (f > 0) text += divide ? "/" : joins[rng() % std::size(joins)];
      text += u.symbol;
      if (power != 1 || rng() % 4 == 0) text += fmt::format("^{}", power);
      const int e = divide ? -power : power;
      factor *= std::pow(u.factor, e);
      dim = dim * u.dim.pow(e);
      too_high = too_high || std::abs(dim.length) > 12 || std::abs(dim.mass) > 12 || std::abs(dim.time) > 12;
    }
    if (too_high) {
      EXPECT_THROW(parse_quantity(text), UnitError) << text;
      continue;
    }
    const Quantity q = parse_quantity(text);
    EXPECT_EQ(q.dimension, dim) << text;
    EXPECT_NEAR(q.value, x * factor, 1e-13 * std::abs(x * factor)) << text;
  }
}

// Text that is not a quantity is a UnitError whose message quotes the text
// and says what is wrong.
TEST(UnitsProperties, RejectsGarbageWithAMessageThatSaysWhy) {
  struct Bad {
    const char* text;
    const char* says;
  };
  const Bad cases[] = {
      {"", "empty value"},
      {"   ", "empty value"},
      {"\t\n", "empty value"},
      {"mm", "expected a number first"},
      {"abc", "expected a number first"},
      {"- 3 m", "expected a number first"},
      {"nan", "must be finite"},
      {"NaN m", "must be finite"},
      {"inf", "must be finite"},
      {"-inf Pa", "must be finite"},
      {"infinity s", "must be finite"},
      {"1e999 m", "out of range"},
      {"-1e400", "out of range"},
      {"1e308 km", "out of range once converted"},
      {"-1.7e308 GPa", "out of range once converted"},
      {"3 furlong", "unknown unit 'furlong'"},
      {"3 mmm", "unknown unit 'mmm'"},
      {"3 kmin", "unknown unit 'kmin'"},
      {"3 m/", "missing after '/'"},
      {"3 m//s", "two '/' in a row"},
      {"3 m^", "small non-zero integer"},
      {"3 m^x", "small non-zero integer"},
      {"3 m^0", "small non-zero integer"},
      {"3 m^99", "small non-zero integer"},
      {"3 m^9*m^9", "to the power 18"},
      {"1 s^-9/s^9", "to the power -18"},
      {"1 nm^9*nm^9/m^9", "to the power"},
      {"3 $", "unexpected character '$'"},
      {"3 m)", "unexpected character ')'"},
      {"3 mm x", "unknown unit 'x'"},
      {"3 mm;", "unexpected character ';'"},
      {"3 mm 4", "unexpected character '4'"},
      {"3 m3", "unexpected character '3'"},
      {"3,5 m", "unexpected character ','"},
      {"1 1", "unexpected character '1'"},
  };
  for (const Bad& b : cases) {
    try {
      const Quantity q = parse_quantity(b.text);
      ADD_FAILURE() << "accepted '" << b.text << "' as " << q.value << " " << si_unit(q.dimension);
    } catch (const UnitError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(b.says), std::string::npos) << "'" << b.text << "': " << msg;
    }
  }
}

// A quantity of one dimension asked for as another is refused, naming both.
TEST(UnitsProperties, RejectsTheWrongDimensionNamingBoth) {
  std::mt19937_64 rng(kSeed + 6);
  const auto& dims = named_dimensions();
  for (const Dimension& have : dims) {
    if (have == kDimensionless) continue;  // a bare number: see below
    for (const Dimension& want : dims) {
      if (want == have) continue;
      const std::string text = fmt::format("{} {}", random_value(rng), si_unit(have));
      const std::string msg = what_of(text, want);
      ASSERT_FALSE(msg.empty()) << "'" << text << "' accepted as " << describe(want);
      EXPECT_NE(msg.find(describe(have)), std::string::npos) << msg;
      EXPECT_NE(msg.find(describe(want)), std::string::npos) << msg;
    }
  }
  // A bare number is dimensionless, not "SI of whatever is asked for".
  EXPECT_NE(what_of("3", kLength).find("dimensionless"), std::string::npos);
  EXPECT_NE(what_of("5 %", kPressure).find("dimensionless"), std::string::npos);
}

// Random bytes: either a finite quantity or a UnitError, nothing else (the
// fuzz target fuzz/fuzz_units.cpp does the same at length).
TEST(UnitsProperties, RandomBytesGiveAQuantityOrAUnitError) {
  const std::string alphabet = "0123456789+-.eE mkgsPaNHzLtbrcPnuGMin%/*^\xC2\xB7\xB5\t;x";
  std::mt19937_64 rng(kSeed + 7);
  int accepted = 0;
  for (int k = 0; k < 20000; ++k) {
    std::string s;
    const int n = static_cast<int>(rng() % 16);
    for (int i = 0; i < n; ++i) s += alphabet[rng() % alphabet.size()];
    try {
      const Quantity q = parse_quantity(s);
      EXPECT_TRUE(std::isfinite(q.value)) << s;
      ++accepted;
    } catch (const UnitError& e) {
      EXPECT_NE(std::string(e.what()), "") << s;
    }
  }
  EXPECT_GT(accepted, 0);
}

// In a scenario a bad value is an InputError with the file, line and column,
// the key and the parser's reason.
TEST(UnitsProperties, ParameterRejectsAreInputErrorsNamingFileLineAndKey) {
  const auto spec =
      mpsoil::params::real("particle_spacing", kLength, std::nullopt, mpsoil::params::greater_than(0.0), "");
  const mpsoil::params::ParseContext ctx{.dimension = 3, .label = "[simulation]"};
  struct Bad {
    const char* toml;
    const char* says;
  };
  const Bad cases[] = {
      {"\"3 kPa\"", "is a pressure or stress (Pa), but a length (m) is expected"},
      {"\"\"", "empty value"},
      {"\"3 mm junk\"", "unknown unit 'junk'"},
      {"\"nan m\"", "must be finite"},
      {"\"1e308 km\"", "out of range"},
      {"nan", "must be finite"},
      {"inf", "must be finite"},
      {"-3.0", "out of range; allowed: > 0 m"},
      {"true", "expected a length (m)"},
  };
  for (const Bad& b : cases) {
    const toml::table t = toml::parse(fmt::format("\n  v = {}", b.toml), std::string_view("spacing.toml"));
    try {
      mpsoil::params::parse_value(*t.get("v"), spec, ctx);
      ADD_FAILURE() << "accepted " << b.toml;
    } catch (const mpsoil::InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("spacing.toml:2:7"), std::string::npos) << msg;
      EXPECT_NE(msg.find("[simulation] particle_spacing"), std::string::npos) << msg;
      EXPECT_NE(msg.find(b.says), std::string::npos) << b.toml << ": " << msg;
    }
  }
}
