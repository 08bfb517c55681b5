#pragma once
// Quantities with units at the input edge: `4 km/s`, `2.785 g/cm^3`,
// `0.87 J/(g K)`. A unit expression is a product / quotient of base units
// (m, g, s, K, Pa, N, J, W, Hz, bar) with SI prefixes (k, M, G, c, m, u, µ, n)
// and integer exponents (`^2`, `^-1`, `²`, `³`), parentheses allowed. The
// value is converted to SI once, here, and its dimension (exponents of L, M,
// T, Θ) is checked against the one the key expects, so a wrong unit is an
// error and never a silent factor of 1000.
#include <stdexcept>
#include <string>
#include <string_view>

namespace whipple::study::units {

// Exponents of length, mass, time and temperature.
struct Dimension {
  int L = 0, M = 0, T = 0, Theta = 0;

  constexpr bool operator==(const Dimension&) const = default;
  constexpr Dimension operator*(const Dimension& o) const {
    return {L + o.L, M + o.M, T + o.T, Theta + o.Theta};
  }
  constexpr Dimension operator/(const Dimension& o) const {
    return {L - o.L, M - o.M, T - o.T, Theta - o.Theta};
  }
  constexpr Dimension pow(int k) const { return {L * k, M * k, T * k, Theta * k}; }
  constexpr bool dimensionless() const { return L == 0 && M == 0 && T == 0 && Theta == 0; }
};

// What a key expects: a dimension and how to describe it in an error
// ("a speed such as `4 km/s`").
struct QuantityKind {
  Dimension dim;
  const char* description;  // e.g. "a speed such as `4 km/s`"
};

namespace kinds {
inline constexpr QuantityKind dimensionless{{0, 0, 0, 0}, "a plain number such as `0.3`"};
inline constexpr QuantityKind length{{1, 0, 0, 0}, "a length such as `1.4 mm`"};
inline constexpr QuantityKind time{{0, 0, 1, 0}, "a time such as `10 us`"};
inline constexpr QuantityKind speed{{1, 0, -1, 0}, "a speed such as `4 km/s`"};
inline constexpr QuantityKind rate{{0, 0, -1, 0}, "a rate such as `1 1/s`"};
inline constexpr QuantityKind mass{{0, 1, 0, 0}, "a mass such as `1.2 g`"};
inline constexpr QuantityKind mass_per_length{{-1, 1, 0, 0}, "a mass per length such as `0.11 g/cm`"};
inline constexpr QuantityKind density{{-3, 1, 0, 0}, "a density such as `2.785 g/cm^3`"};
inline constexpr QuantityKind pressure{{-1, 1, -2, 0}, "a pressure or modulus such as `27.6 GPa`"};
inline constexpr QuantityKind temperature{{0, 0, 0, 1}, "a temperature such as `300 K`"};
inline constexpr QuantityKind specific_heat{{2, 0, -2, -1}, "a specific heat such as `0.87 J/(g K)`"};
inline constexpr QuantityKind energy_per_area{{0, 1, -2, 0}, "an energy per area such as `0.71 MJ/m^2`"};
inline constexpr QuantityKind energy_per_length{{1, 1, -2, 0}, "an energy per length such as `2 kJ/m`"};
inline constexpr QuantityKind energy{{2, 1, -2, 0}, "an energy such as `5 J`"};
}  // namespace kinds

// A malformed quantity or unit, or one of the wrong dimension. The message
// says what was expected and what was given; the caller adds the position.
class UnitError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The SI factor and dimension of a unit expression such as `J/(g K)`.
struct Unit {
  double factor = 1;
  Dimension dim;
};
Unit parse_unit(std::string_view expression);

// A number and its unit, both as written: `4 km/s` -> {4, "km/s"}. The unit
// may follow the number without a space (`4km/s`, the form --set options use).
struct SplitQuantity {
  double number = 0;
  std::string unit;  // empty for a plain number
};
SplitQuantity split_quantity(std::string_view text);

// Parses `text` and returns its value in SI, checking the dimension against
// `kind`. A plain number is accepted only for a dimensionless kind, or when
// it is exactly 0 (zero needs no unit). Non-finite values are rejected.
double parse_quantity(std::string_view text, const QuantityKind& kind);

// A dimension in words when it is one of the kinds above ("a length"),
// otherwise as exponents ("L^2 M T^-2").
std::string describe(const Dimension& dim);

}  // namespace whipple::study::units

namespace whipple::study {

// Times as text, for messages and progress lines.
// "1.2 us", "350 ns", "12 ms": a time in the nearest SI prefix.
std::string format_sim_time(double seconds);
// "9 s", "3 min 12 s", "2 h 05 min": a wall-clock duration.
std::string format_duration(double seconds);

}  // namespace whipple::study
