#include "study/threshold_search.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace whipple::study {

const char* to_string(SearchState s) {
  switch (s) {
    case SearchState::Searching: return "searching";
    case SearchState::Converged: return "converged";
    case SearchState::NoLimitInRange: return "no_limit";
    case SearchState::Inconsistent: return "inconsistent";
  }
  return "?";
}

namespace {
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
bool seen(const std::vector<Observation>& done, double v) {
  return std::any_of(done.begin(), done.end(), [&](const Observation& o) { return o.value == v; });
}
}  // namespace

SearchStatus derive_search(const SearchSettings& s, const std::vector<Observation>& done) {
  SearchStatus out;
  // Work in u = ±x so that failure always lies at large u; map back at the end.
  const double sign = s.failure_side == FailureSide::Above ? 1.0 : -1.0;
  auto to_x = [&](double u) { return sign * u; };
  const double u_lo = std::min(sign * s.lo, sign * s.hi);
  const double u_hi = std::max(sign * s.lo, sign * s.hi);
  const double ub_lo = std::min(sign * s.bound_lo, sign * s.bound_hi);
  const double ub_hi = std::max(sign * s.bound_lo, sign * s.bound_hi);

  // The two ends of the first bracket come first (and may run together).
  for (double x : {s.lo, s.hi})
    if (!seen(done, x)) out.next.push_back(x);
  if (!out.next.empty()) return out;

  std::optional<double> a, b;            // largest safe u, smallest failing u
  double u_min = u_lo, u_max = u_hi;     // the span probed so far
  for (const Observation& o : done) {
    const double u = sign * o.value;
    u_min = std::min(u_min, u);
    u_max = std::max(u_max, u);
    if (o.failure) b = b ? std::min(*b, u) : u;
    else a = a ? std::max(*a, u) : u;
  }
  if (a) out.safe = to_x(*a);
  if (b) out.fail = to_x(*b);

  if (a && b) {
    if (*a > *b) {
      out.state = SearchState::Inconsistent;
      out.message = "outcomes are not monotonic: safe at " + num(to_x(*a)) +
                    " beyond a failure at " + num(to_x(*b));
      return out;
    }
    const double width = *b - *a;
    if (width <= s.tolerance) {
      out.state = SearchState::Converged;
      out.threshold = to_x(0.5 * (*a + *b));
      out.threshold_uncertainty = 0.5 * width;
      return out;
    }
    const double mid = 0.5 * (*a + *b);
    if (mid <= *a || mid >= *b) {  // the bracket is below the resolution of a double
      out.state = SearchState::Converged;
      out.threshold = to_x(mid);
      out.threshold_uncertainty = 0.5 * width;
      return out;
    }
    out.next.push_back(to_x(mid));
    return out;
  }
  const double span = u_max - u_min;
  if (!b) {  // all safe: widen towards failure
    if (u_max >= ub_hi) {
      out.state = SearchState::NoLimitInRange;
      out.message = "no failure up to the bound " + num(to_x(ub_hi));
      return out;
    }
    out.next.push_back(to_x(std::min(u_max + span, ub_hi)));
    return out;
  }
  // all failing: widen towards safety
  if (u_min <= ub_lo) {
    out.state = SearchState::NoLimitInRange;
    out.message = "failure down to the bound " + num(to_x(ub_lo));
    return out;
  }
  out.next.push_back(to_x(std::max(u_min - span, ub_lo)));
  return out;
}

MetricAtLimit metric_at_limit(const std::vector<Observation>& done, db::Metric m) {
  std::vector<db::MetricSample> samples;
  for (const Observation& o : done) samples.push_back({m == db::Metric::EMax ? o.e_max : o.i_max, o.failure});
  return db::separate(samples);
}

int bisection_runs(const SearchSettings& s) {
  const double w = std::abs(s.hi - s.lo);
  int k = 0;
  for (double width = w; width > s.tolerance; width *= 0.5) ++k;
  return 2 + k;
}

int max_search_runs(const SearchSettings& s) {
  // Synthetic thresholds on a fine grid through the bounds and just beyond
  // them; the search is deterministic, so the worst of them is the bound.
  const double lo = std::min(s.bound_lo, s.bound_hi), hi = std::max(s.bound_lo, s.bound_hi);
  const double pad = 0.01 * (hi - lo) + s.tolerance;
  const int n = 400;
  int worst = 0;
  for (int i = 0; i <= n; ++i) {
    const double t = (lo - pad) + (hi - lo + 2 * pad) * i / n;
    std::vector<Observation> done;
    for (int guard = 0; guard < 10000; ++guard) {
      const SearchStatus st = derive_search(s, done);
      if (st.state != SearchState::Searching) break;
      for (double v : st.next) {
        const bool fail = s.failure_side == FailureSide::Above ? v >= t : v <= t;
        done.push_back({v, fail, std::nullopt, std::nullopt});
      }
    }
    worst = std::max(worst, static_cast<int>(done.size()));
  }
  return worst;
}

SearchStatus derive_sweep(const std::vector<double>& values, const std::vector<Observation>& done) {
  SearchStatus out;
  for (double v : values)
    if (!seen(done, v)) out.next.push_back(v);
  out.state = out.next.empty() ? SearchState::Converged : SearchState::Searching;
  return out;
}

}  // namespace whipple::study
