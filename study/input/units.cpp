#include "study/input/units.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace whipple::study::units {

namespace {

struct BaseUnit {
  std::string_view name;
  double factor;
  Dimension dim;
};

// The gram (not the kilogram) is the base so that prefixes compose: kg, mg.
constexpr std::array<BaseUnit, 12> kBaseUnits{{
    {"m", 1.0, {1, 0, 0, 0}},
    {"g", 1e-3, {0, 1, 0, 0}},
    {"s", 1.0, {0, 0, 1, 0}},
    {"K", 1.0, {0, 0, 0, 1}},
    {"Pa", 1.0, {-1, 1, -2, 0}},
    {"N", 1.0, {1, 1, -2, 0}},
    {"J", 1.0, {2, 1, -2, 0}},
    {"W", 1.0, {2, 1, -3, 0}},
    {"Hz", 1.0, {0, 0, -1, 0}},
    {"bar", 1e5, {-1, 1, -2, 0}},
    {"min", 60.0, {0, 0, 1, 0}},   // wall-clock durations (checkpoint intervals)
    {"h", 3600.0, {0, 0, 1, 0}},
}};

struct Prefix {
  std::string_view text;
  double factor;
};

constexpr std::array<Prefix, 9> kPrefixes{{
    {"k", 1e3}, {"M", 1e6}, {"G", 1e9}, {"c", 1e-2}, {"m", 1e-3},
    {"u", 1e-6}, {"\xC2\xB5", 1e-6} /* µ micro sign */, {"\xCE\xBC", 1e-6} /* μ Greek mu */,
    {"n", 1e-9},
}};

const BaseUnit* find_base(std::string_view name) {
  for (const auto& b : kBaseUnits)
    if (b.name == name) return &b;
  return nullptr;
}

bool is_name_byte(std::string_view s, std::size_t i, std::size_t* len) {
  const unsigned char c = static_cast<unsigned char>(s[i]);
  if ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z')) { *len = 1; return true; }
  // µ (C2 B5) and μ (CE BC), the two ways of writing micro.
  if (i + 1 < s.size()) {
    const unsigned char d = static_cast<unsigned char>(s[i + 1]);
    if ((c == 0xC2 && d == 0xB5) || (c == 0xCE && d == 0xBC)) { *len = 2; return true; }
  }
  return false;
}

// Recursive descent over the unit grammar:
//   product := factor { ('*' | '·' | ' ' | '/') factor }
//   factor  := primary [ '^' ['-'|'+'] digits | '²' | '³' ]
//   primary := '(' product ')' | name | '1'
class UnitParser {
 public:
  explicit UnitParser(std::string_view text) : s_(text) {}

  Unit parse() {
    skip_space();
    if (at_end()) fail("empty unit");
    Unit u = product();
    skip_space();
    if (!at_end()) fail("unexpected `" + std::string(s_.substr(i_)) + "`");
    return u;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw UnitError("cannot read the unit `" + std::string(s_) + "`: " + why);
  }
  bool at_end() const { return i_ >= s_.size(); }
  void skip_space() {
    while (!at_end() && (s_[i_] == ' ' || s_[i_] == '\t')) ++i_;
  }
  bool starts_primary() const {
    if (at_end()) return false;
    std::size_t len;
    return s_[i_] == '(' || s_[i_] == '1' || is_name_byte(s_, i_, &len);
  }
  bool at_middle_dot() const {
    return i_ + 1 < s_.size() && static_cast<unsigned char>(s_[i_]) == 0xC2 &&
           static_cast<unsigned char>(s_[i_ + 1]) == 0xB7;
  }

  Unit product() {
    Unit u = factor();
    bool after_division = false;
    for (;;) {
      const std::size_t before = i_;
      skip_space();
      const bool spaced = i_ > before;
      if (at_end() || s_[i_] == ')') break;
      char op;
      if (s_[i_] == '/') { op = '/'; ++i_; }
      else if (s_[i_] == '*') { op = '*'; ++i_; }
      else if (at_middle_dot()) { op = '*'; i_ += 2; }
      else if (spaced && starts_primary()) op = '*';
      else break;
      if (op == '*' && after_division)
        // `J/g K` reads as (J/g)·K to a parser but as J/(g K) to a person.
        fail("a product after `/` is ambiguous; use parentheses, e.g. `J/(g K)`");
      skip_space();
      const Unit f = factor();
      if (op == '/') {
        u.factor /= f.factor;
        u.dim = u.dim / f.dim;
        after_division = true;
      } else {
        u.factor *= f.factor;
        u.dim = u.dim * f.dim;
      }
    }
    return u;
  }

  Unit factor() {
    Unit u = primary();
    int exponent = 1;
    if (!at_end() && s_[i_] == '^') {
      ++i_;
      int sign = 1;
      if (!at_end() && (s_[i_] == '-' || s_[i_] == '+')) { sign = s_[i_] == '-' ? -1 : 1; ++i_; }
      const std::size_t start = i_;
      while (!at_end() && s_[i_] >= '0' && s_[i_] <= '9') ++i_;
      if (i_ == start) fail("`^` must be followed by an integer exponent");
      exponent = sign * std::stoi(std::string(s_.substr(start, i_ - start)));
    } else if (i_ + 1 < s_.size() && static_cast<unsigned char>(s_[i_]) == 0xC2 &&
               (static_cast<unsigned char>(s_[i_ + 1]) == 0xB2 ||
                static_cast<unsigned char>(s_[i_ + 1]) == 0xB3)) {
      exponent = static_cast<unsigned char>(s_[i_ + 1]) == 0xB2 ? 2 : 3;  // ² ³
      i_ += 2;
    }
    if (exponent != 1) {
      u.factor = std::pow(u.factor, exponent);
      u.dim = u.dim.pow(exponent);
    }
    return u;
  }

  Unit primary() {
    if (at_end()) fail("a unit is missing at the end");
    if (s_[i_] == '(') {
      ++i_;
      skip_space();
      Unit u = product();
      skip_space();
      if (at_end() || s_[i_] != ')') fail("missing `)`");
      ++i_;
      return u;
    }
    if (s_[i_] == '1') {  // `1/s`
      ++i_;
      return Unit{};
    }
    const std::size_t start = i_;
    std::size_t len;
    while (!at_end() && is_name_byte(s_, i_, &len)) i_ += len;
    if (i_ == start) fail("unexpected `" + std::string(s_.substr(i_, 1)) + "`");
    return named(s_.substr(start, i_ - start));
  }

  Unit named(std::string_view name) const {
    if (const BaseUnit* b = find_base(name)) return {b->factor, b->dim};
    for (const auto& p : kPrefixes) {
      if (name.size() <= p.text.size() || name.substr(0, p.text.size()) != p.text) continue;
      if (const BaseUnit* b = find_base(name.substr(p.text.size())))
        return {p.factor * b->factor, b->dim};
    }
    throw UnitError("unknown unit `" + std::string(name) + "` in `" + std::string(s_) +
                    "` (known: m, g, s, K, Pa, N, J, W, Hz, bar with prefixes k, M, G, c, m, u, µ, n)");
  }

  std::string_view s_;
  std::size_t i_ = 0;
};

constexpr std::array<const QuantityKind*, 14> kNamedKinds{{
    &kinds::length, &kinds::time, &kinds::speed, &kinds::rate, &kinds::mass,
    &kinds::mass_per_length, &kinds::density, &kinds::pressure, &kinds::temperature,
    &kinds::specific_heat, &kinds::energy_per_area, &kinds::energy_per_length, &kinds::energy,
    &kinds::dimensionless,
}};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

Unit parse_unit(std::string_view expression) { return UnitParser(expression).parse(); }

SplitQuantity split_quantity(std::string_view text) {
  const std::string_view t = trim(text);
  if (t.empty()) throw UnitError("empty value");
  const char* first = t.data();
  const char* last = t.data() + t.size();
  if (*first == '+') ++first;  // from_chars takes no leading '+'
  SplitQuantity q;
  const auto res = std::from_chars(first, last, q.number, std::chars_format::general);
  if (res.ec != std::errc() || res.ptr == first)
    throw UnitError("`" + std::string(t) + "` does not start with a number");
  if (!std::isfinite(q.number)) throw UnitError("`" + std::string(t) + "` is not a finite number");
  q.unit = std::string(trim(std::string_view(res.ptr, static_cast<std::size_t>(last - res.ptr))));
  return q;
}

std::string describe(const Dimension& dim) {
  for (const QuantityKind* k : kNamedKinds) {
    if (!(k->dim == dim)) continue;
    const std::string_view d = k->description;
    const auto such = d.find(" such as");
    return std::string(such == std::string_view::npos ? d : d.substr(0, such));
  }
  std::ostringstream out;
  const char* names[4] = {"L", "M", "T", "Θ"};
  const int exps[4] = {dim.L, dim.M, dim.T, dim.Theta};
  bool first = true;
  for (int k = 0; k < 4; ++k) {
    if (exps[k] == 0) continue;
    if (!first) out << ' ';
    out << names[k];
    if (exps[k] != 1) out << '^' << exps[k];
    first = false;
  }
  return "a quantity of dimension " + out.str();
}

double parse_quantity(std::string_view text, const QuantityKind& kind) {
  const std::string shown(trim(text));
  SplitQuantity q;
  try {
    q = split_quantity(text);
  } catch (const UnitError&) {
    throw UnitError("expected " + std::string(kind.description) + ", got `" + shown + "`");
  }
  if (q.unit.empty()) {
    if (kind.dim.dimensionless() || q.number == 0.0) return q.number;
    throw UnitError("expected " + std::string(kind.description) + ", got `" + shown +
                    "` without a unit");
  }
  Unit u;
  try {
    u = parse_unit(q.unit);
  } catch (const UnitError& e) {
    throw UnitError("expected " + std::string(kind.description) + ", got `" + shown + "`: " +
                    e.what());
  }
  if (!(u.dim == kind.dim))
    throw UnitError("expected " + std::string(kind.description) + ", got `" + shown + "` (" +
                    describe(u.dim) + ")");
  const double v = q.number * u.factor;
  if (!std::isfinite(v)) throw UnitError("`" + shown + "` overflows in SI units");
  return v;
}

}  // namespace whipple::study::units

namespace whipple::study {

std::string format_sim_time(double s) {
  const double a = std::abs(s);
  const char* unit = "s";
  double v = s;
  if (a == 0) { unit = "us"; v = 0; }
  else if (a < 1e-6) { unit = "ns"; v = s * 1e9; }
  else if (a < 1e-3) { unit = "us"; v = s * 1e6; }
  else if (a < 1) { unit = "ms"; v = s * 1e3; }
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.4g %s", v, unit);
  return buf;
}

std::string format_duration(double s) {
  char buf[48];
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 60) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%d min %02d s", int(s / 60), int(s) % 60);
  else std::snprintf(buf, sizeof buf, "%d h %02d min", int(s / 3600), int(s / 60) % 60);
  return buf;
}

}  // namespace whipple::study
