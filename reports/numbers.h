#pragma once
// Numbers as an engineer writes them in a report (docs/reports.md "Numbers"):
// a measured value with its uncertainty rounded to the uncertainty's
// precision, `4.9 ± 0.5`, not `4.89804 ± 0.531`. The uncertainty keeps one
// significant digit, two when that digit would be a 1 (0.13, not 0.1: one
// digit would change it by up to 40 %); the value is rounded to the same
// decimal place; halves round away from zero (0.25 → 0.3), so an
// uncertainty is never written smaller than it is. Values without an
// uncertainty keep four significant digits.
// The CSVs of a report keep every digit; only what people read is rounded.
#include <string>

namespace whipple::reports {

// "4.9 ± 0.5"; u <= 0 (or not finite) gives the value alone, as plain_number.
std::string with_uncertainty(double value, double u);
// "4.9 ± 0.5 MJ/m²" (unit empty: none).
std::string with_uncertainty(double value, double u, const std::string& unit);
// Four significant digits, no exponent for ordinary magnitudes: 3.375, 0.011, 16.
std::string plain_number(double value);
// The decimal place the rule rounds to: 1 for u = 0.5 (tenths), 2 for u =
// 0.13, -3 for u = 12000 (thousands); what the report's tests check against.
int rounding_decimals(double u);

}  // namespace whipple::reports
