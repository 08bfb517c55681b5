// The report's rounding rule (docs/reports.md "Numbers"): the uncertainty to
// one significant digit (two when it is a 1), the value to the same place.
#include <gtest/gtest.h>

#include "reports/numbers.h"

using namespace whipple::reports;

TEST(ReportNumbers, ValuesAreRoundedToTheirUncertaintysPrecision) {
  // The quickstart's old Ê_max,b as printed before the rule: 4.89804 ± 0.531.
  EXPECT_EQ(with_uncertainty(4.89804, 0.531), "4.9 ± 0.5");
  EXPECT_EQ(with_uncertainty(0.4213, 0.0287, "MJ/m²"), "0.42 ± 0.03 MJ/m²");
  // A leading 1 keeps two digits: a bisection's half width of 0.125 km/s;
  // halves round away from zero (never a smaller uncertainty than measured).
  EXPECT_EQ(with_uncertainty(3.375, 0.125, "km/s"), "3.38 ± 0.13 km/s");
  EXPECT_EQ(with_uncertainty(3.25, 0.25, "km/s"), "3.3 ± 0.3 km/s");
  EXPECT_EQ(with_uncertainty(0.449, 0.015), "0.449 ± 0.015");
  // A digit that carries: 0.096 is 0.10 at one digit, so two places.
  EXPECT_EQ(with_uncertainty(2.4567, 0.096), "2.46 ± 0.10");
  // Large values round to tens, hundreds, thousands.
  EXPECT_EQ(with_uncertainty(715432.0, 12000.0), "715000 ± 12000");
  EXPECT_EQ(with_uncertainty(523.4, 41.0), "520 ± 40");
  // No uncertainty: four significant digits and no float artefacts.
  EXPECT_EQ(with_uncertainty(0.011000000000000001, 0), "0.011");
  EXPECT_EQ(plain_number(16.0), "16");
  EXPECT_EQ(plain_number(3.375), "3.375");
  EXPECT_EQ(plain_number(0.0110000001), "0.011");
  EXPECT_EQ(plain_number(-0.0), "0");
  EXPECT_EQ(rounding_decimals(0.5), 1);
  EXPECT_EQ(rounding_decimals(0.13), 2);
  EXPECT_EQ(rounding_decimals(12000), -3);
}
