#include <gtest/gtest.h>

#include "units/units.hpp"

using namespace mpsoil::units;

TEST(Units, ConvertsTheScenarioExamplesToSI) {
  EXPECT_DOUBLE_EQ(parse_as("3 mm", kLength), 0.003);
  EXPECT_DOUBLE_EQ(parse_as("60 kPa", kPressure), 60000.0);
  EXPECT_DOUBLE_EQ(parse_as("17000 Pa*s", kViscosity), 17000.0);
  EXPECT_DOUBLE_EQ(parse_as("17000 Pa.s", kViscosity), 17000.0);
  EXPECT_DOUBLE_EQ(parse_as("17000 Pa s", kViscosity), 17000.0);
  EXPECT_DOUBLE_EQ(parse_as("17000 Pa\xC2\xB7s", kViscosity), 17000.0);
  EXPECT_DOUBLE_EQ(parse_as("1 %/min", kRate), 0.01 / 60.0);
  EXPECT_DOUBLE_EQ(parse_as("20 min", kTime), 1200.0);
  EXPECT_DOUBLE_EQ(parse_as("1 h", kTime), 3600.0);
  EXPECT_DOUBLE_EQ(parse_as("1600 kg/m^3", kDensity), 1600.0);
  EXPECT_NEAR(parse_as("1.6 g/cm^3", kDensity), 1600.0, 1e-9);
  EXPECT_DOUBLE_EQ(parse_as("9.81 m/s^2", kAcceleration), 9.81);
  EXPECT_DOUBLE_EQ(parse_as("9.81 m*s^-2", kAcceleration), 9.81);
  EXPECT_DOUBLE_EQ(parse_as("1 mm/min", kVelocity), 1e-3 / 60.0);
  EXPECT_DOUBLE_EQ(parse_as("0.002 N/m", kSurfaceTension), 0.002);
  EXPECT_DOUBLE_EQ(parse_as("1 cP", kViscosity), 1e-3);
  EXPECT_DOUBLE_EQ(parse_as("5 %", kDimensionless), 0.05);
  EXPECT_DOUBLE_EQ(parse_as("2.5", kDimensionless), 2.5);
  EXPECT_DOUBLE_EQ(parse_as("  +4 um ", kLength), 4e-6);
  EXPECT_DOUBLE_EQ(parse_as("1e-3 MPa", kPressure), 1000.0);
}

TEST(Units, MinuteIsNotMilliInch) {
  // "min" must be the minute, "m" alone the metre, "ms" the millisecond.
  EXPECT_DOUBLE_EQ(parse_as("1 min", kTime), 60.0);
  EXPECT_DOUBLE_EQ(parse_as("1 ms", kTime), 1e-3);
  EXPECT_DOUBLE_EQ(parse_as("2 m", kLength), 2.0);
}

TEST(Units, RejectsMalformedText) {
  for (const char* bad : {"", "   ", "mm", "3 mmm", "3 m/", "3 m//s", "3 m^x", "3 m^0", "1e999 m", "nan m",
                          "3 $", "3 kmin", "3 m^99"}) {
    EXPECT_THROW(parse_quantity(bad), UnitError) << "accepted: '" << bad << "'";
  }
}

TEST(Units, RejectsTheWrongDimensionWithAClearMessage) {
  try {
    parse_as("3 kPa", kLength);
    FAIL() << "no error";
  } catch (const UnitError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("pressure"), std::string::npos) << msg;
    EXPECT_NE(msg.find("length"), std::string::npos) << msg;
  }
}

TEST(Units, UnknownUnitMessageListsKnownUnits) {
  try {
    parse_quantity("3 furlong");
    FAIL() << "no error";
  } catch (const UnitError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("unknown unit 'furlong'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("Pa"), std::string::npos) << msg;
  }
}

TEST(Units, SiUnitNamesAndDimensionAlgebra) {
  EXPECT_EQ(si_unit(kViscosity), "Pa*s");
  EXPECT_EQ(si_unit(kPressure / kLength), "kg/m^2*s^2");
  EXPECT_EQ(kPressure * kTime, kViscosity);
  EXPECT_EQ(kLength.pow(3), (Dimension{3, 0, 0}));
}
