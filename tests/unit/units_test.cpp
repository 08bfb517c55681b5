// Quantities with units: conversions to SI against hand-computed values, and
// the errors for a missing unit, a wrong dimension and malformed units.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "study/input/units.h"

namespace u = whipple::study::units;
namespace k = whipple::study::units::kinds;

namespace {

// Relative comparison: prefixes and powers introduce a few ulps of rounding.
void expect_si(const std::string& text, const u::QuantityKind& kind, double expected) {
  const double v = u::parse_quantity(text, kind);
  EXPECT_NEAR(v, expected, 1e-14 * std::abs(expected)) << text;
}

std::string error_of(const std::string& text, const u::QuantityKind& kind) {
  try {
    u::parse_quantity(text, kind);
  } catch (const u::UnitError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Units, PaperValuesConvertToSI) {
  expect_si("4 km/s", k::speed, 4000.0);
  expect_si("1.4 mm", k::length, 1.4e-3);
  // 0.11 g/cm = 0.11e-3 kg / 1e-2 m = 0.011 kg/m, the projectile's m'.
  expect_si("0.11 g/cm", k::mass_per_length, 0.011);
  expect_si("2.785 g/cm^3", k::density, 2785.0);
  expect_si("27.6 GPa", k::pressure, 27.6e9);
  // 0.87 J/(g K) = 870 J/(kg K).
  expect_si("0.87 J/(g K)", k::specific_heat, 870.0);
  expect_si("10 us", k::time, 1e-5);
  expect_si("0.71 MJ/m^2", k::energy_per_area, 7.1e5);
  expect_si("300 K", k::temperature, 300.0);
}

TEST(Units, PrefixesAndSpellings) {
  expect_si("10 \xC2\xB5s", k::time, 1e-5);  // µ, the micro sign
  expect_si("10 \xCE\xBCs", k::time, 1e-5);  // μ, the Greek letter
  expect_si("3 ns", k::time, 3e-9);
  expect_si("2 cm", k::length, 0.02);
  expect_si("5 kg", k::mass, 5.0);
  expect_si("265 MPa", k::pressure, 2.65e8);
  expect_si("1.5 Mbar", k::pressure, 1.5e11);  // 1 bar = 1e5 Pa
  expect_si("4km/s", k::speed, 4000.0);        // the --set form, no space
  expect_si("-3 km/s", k::speed, -3000.0);
  expect_si("+2 mm", k::length, 2e-3);
  expect_si("1e-3 m", k::length, 1e-3);
  expect_si("2.785 g/cm\xC2\xB3", k::density, 2785.0);   // cm³
  expect_si("1 1/s", k::rate, 1.0);
  expect_si("2 s^-1", k::rate, 2.0);
  expect_si("3 Hz", k::rate, 3.0);
  expect_si("0.87 J/g/K", k::specific_heat, 870.0);
  expect_si("0.87 J g^-1 K^-1", k::specific_heat, 870.0);
  expect_si("1 kg*m/s^2/m^2", k::pressure, 1.0);    // N/m²
  expect_si("1 kg\xC2\xB7m^-1\xC2\xB7s^-2", k::pressure, 1.0);  // middle dot
  expect_si("7 N/mm^2", k::pressure, 7e6);           // 1 N/mm² = 1 MPa
  expect_si("2 kJ/m", k::energy_per_length, 2000.0);
  // Wall-clock durations (checkpoint intervals): 1 min = 60 s, 1 h = 3600 s;
  // "ms" stays the millisecond, not a metre-second.
  expect_si("10 min", k::time, 600.0);
  expect_si("1.5 h", k::time, 5400.0);
  expect_si("250 ms", k::time, 0.25);
}

TEST(Units, PlainNumbers) {
  expect_si("0.3", k::dimensionless, 0.3);
  expect_si("-1.5", k::dimensionless, -1.5);
  // Zero is zero in every unit, so it needs none.
  expect_si("0", k::speed, 0.0);
}

TEST(Units, UnitExpressionFactorsAndDimensions) {
  const u::Unit j_per_gk = u::parse_unit("J/(g K)");
  EXPECT_NEAR(j_per_gk.factor, 1000.0, 1e-12);
  EXPECT_EQ(j_per_gk.dim, (u::Dimension{2, 0, -2, -1}));
  const u::Unit gpa = u::parse_unit("GPa");
  EXPECT_EQ(gpa.dim, (u::Dimension{-1, 1, -2, 0}));
  EXPECT_DOUBLE_EQ(gpa.factor, 1e9);
  // (mm)^2 is 1e-6 m², not milli-(m²).
  EXPECT_NEAR(u::parse_unit("mm^2").factor, 1e-6, 1e-20);
  EXPECT_NEAR(u::parse_unit("(km/s)^2").factor, 1e6, 1e-8);
  EXPECT_EQ(u::parse_unit("(km/s)^2").dim, (u::Dimension{2, 0, -2, 0}));
}

TEST(Units, WrongDimensionSaysWhatWasExpectedAndGiven) {
  EXPECT_EQ(error_of("4 km", k::speed), "expected a speed such as `4 km/s`, got `4 km` (a length)");
  const std::string e = error_of("27.6 GPa", k::density);
  EXPECT_NE(e.find("expected a density such as `2.785 g/cm^3`"), std::string::npos) << e;
  EXPECT_NE(e.find("a pressure or modulus"), std::string::npos) << e;
  EXPECT_NE(error_of("3 mm", k::dimensionless).find("expected a plain number"), std::string::npos);
}

TEST(Units, MissingUnitIsAnError) {
  EXPECT_EQ(error_of("4", k::speed), "expected a speed such as `4 km/s`, got `4` without a unit");
  EXPECT_NE(error_of("1.4", k::length).find("without a unit"), std::string::npos);
}

TEST(Units, MalformedInputIsAnError) {
  EXPECT_NE(error_of("4 kms", k::speed).find("unknown unit `kms`"), std::string::npos);
  EXPECT_NE(error_of("fast", k::speed).find("got `fast`"), std::string::npos);
  EXPECT_NE(error_of("4 m^", k::length).find("integer exponent"), std::string::npos);
  EXPECT_NE(error_of("4 (m", k::length).find("missing `)`"), std::string::npos);
  EXPECT_NE(error_of("inf m", k::length), "");
  EXPECT_NE(error_of("nan", k::dimensionless), "");
  // `J/g K` is (J/g)·K to a parser but J/(g K) to a reader: refused.
  EXPECT_NE(error_of("0.87 J/g K", k::specific_heat).find("ambiguous"), std::string::npos);
  EXPECT_NE(error_of("", k::length), "");
}

TEST(Units, DescribeNamesKnownDimensions) {
  EXPECT_EQ(u::describe(u::Dimension{2, 1, -2, 0}), "an energy");
  EXPECT_EQ(u::describe(u::Dimension{1, 0, -1, 0}), "a speed");
  EXPECT_EQ(u::describe(u::Dimension{3, 0, 0, 0}), "a quantity of dimension L^3");
}
