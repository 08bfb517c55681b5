#pragma once
// What a study file says about one threshold search: its bracket, bounds,
// tolerance, the side on which the variable fails and the method. Read by
// study/input/study_spec.*, used by study/search/threshold_search.*.

namespace whipple::study {

// Which side of the threshold fails: impact velocity and projectile mass fail
// above it, shield and wall thickness below it.
enum class FailureSide { Above, Below };

struct SearchSettings {
  double lo = 0, hi = 0;              // the first bracket, lo < hi
  double bound_lo = 0, bound_hi = 0;  // widening stays inside; bound_lo <= lo, hi <= bound_hi
  double tolerance = 0;               // stop when the bracket is no wider than this
  FailureSide failure_side = FailureSide::Above;
  bool guided = true;                 // use a LoadGuide when given; false: plain bisection
};

}  // namespace whipple::study
