#include "reports/numbers.h"

#include <cmath>
#include <cstdio>

namespace whipple::reports {

int rounding_decimals(double u) {
  // The position of u's leading digit, then one digit more when it is a 1.
  const int lead = static_cast<int>(std::floor(std::log10(u)));
  int decimals = -lead;
  const double first = u / std::pow(10.0, lead);  // in [1, 10)
  if (first < 1.95) ++decimals;  // 0.14 keeps two digits; 0.196 rounds to 0.2, one
  return decimals;
}

namespace {
// `x` rounded to `decimals` places (negative: to tens, hundreds, ...), printed without an exponent.
// Halves round away from zero (0.25 -> 0.3: an uncertainty is never written smaller than it is).
std::string fixed(double x, int decimals) {
  char b[64];
  if (decimals >= 0) {
    const double k = std::pow(10.0, decimals);
    std::snprintf(b, sizeof b, "%.*f", decimals, std::round(x * k) / k);
  } else {
    const double step = std::pow(10.0, -decimals);
    std::snprintf(b, sizeof b, "%.0f", std::round(x / step) * step);
  }
  std::string s = b;
  if (s == "-0" || s.rfind("-0.", 0) == 0) {  // no negative zero
    bool zero = true;
    for (char c : s) zero = zero && (c == '-' || c == '0' || c == '.');
    if (zero) s.erase(0, 1);
  }
  return s;
}
}  // namespace

std::string plain_number(double v) {
  if (!std::isfinite(v)) return "—";
  if (v == 0) return "0";
  const double a = std::abs(v);
  if (a >= 1e-3 && a < 1e7) {
    // Four significant digits, trailing zeros dropped: 16, 3.375, 0.011.
    const int lead = static_cast<int>(std::floor(std::log10(a)));
    std::string s = fixed(v, std::max(0, 3 - lead));
    if (s.find('.') != std::string::npos) {
      while (s.back() == '0') s.pop_back();
      if (s.back() == '.') s.pop_back();
    }
    return s;
  }
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

std::string with_uncertainty(double v, double u) {
  if (!(u > 0) || !std::isfinite(u) || !std::isfinite(v)) return plain_number(v);
  int d = rounding_decimals(u);
  // Rounding can carry the uncertainty's digit up (0.096 -> 0.10): round again at its new precision.
  const double ur = std::round(u * std::pow(10.0, d)) / std::pow(10.0, d);
  d = rounding_decimals(ur);
  if (d > 12 || d < -12) {  // beyond fixed notation: both in the same exponent form
    char b[64];
    std::snprintf(b, sizeof b, "%.2g ± %.1g", v, u);
    return b;
  }
  return fixed(v, d) + " ± " + fixed(u, d);
}

std::string with_uncertainty(double v, double u, const std::string& unit) {
  const std::string t = with_uncertainty(v, u);
  return unit.empty() ? t : t + " " + unit;
}

}  // namespace whipple::reports
