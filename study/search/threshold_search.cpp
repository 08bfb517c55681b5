#include "study/search/threshold_search.h"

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
// The pair's spacing, in tolerances: two runs this far apart on either side
// of a limit close its bracket (guided_point, guided_start, the pair's
// second run).
constexpr double kPairGap = 0.9;

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
bool seen(const std::vector<Observation>& done, double v) {
  return std::any_of(done.begin(), done.end(), [&](const Observation& o) { return o.value == v; });
}
}  // namespace

std::optional<double> guided_point(double a, double b, double load_a, double load_b, double target,
                                   double tolerance, double sign) {
  if (!(load_a > 0) || !(load_b > load_a) || !(target > load_a) || !(target < load_b)) return std::nullopt;
  const double xa = sign * a, xb = sign * b;
  if (!(xa > 0) || !(xb > 0)) return std::nullopt;
  // L = c x^k through both ends: x* = xa (target / La)^(1/k).
  const double k = std::log(load_b / load_a) / std::log(xb / xa);
  if (!std::isfinite(k) || k == 0) return std::nullopt;
  const double limit = sign * xa * std::pow(target / load_a, 1.0 / k);
  if (!std::isfinite(limit)) return std::nullopt;
  // Not on the predicted limit itself (a run there leaves it at the end of
  // the new bracket, for bisection to creep up to) but just across it, on
  // the side that leaves the smaller bracket: P expected when the limit is
  // in the lower half, NP in the upper; the run after, from the other side,
  // then closes a bracket of 0.9 t around it.
  const double u = limit < 0.5 * (a + b) ? limit + 0.5 * kPairGap * tolerance : limit - 0.5 * kPairGap * tolerance;
  // The guard: bisection closes a bracket of width W in R = ceil(log2(W/t))
  // runs; a point that leaves at most t·2^(R−1) on either side keeps that.
  const double width = b - a;
  const int R = static_cast<int>(std::ceil(std::log2(width / tolerance) - 1e-12));
  // (A hair inside t·2^(R−1), so that rounding never leaves a bracket just
  // over a power-of-two multiple of the tolerance.)
  const double half_budget = tolerance * std::ldexp(1.0, R - 1) * (1 - 1e-9);
  const double lo = a + std::max(0.0, width - half_budget), hi = a + std::min(width, half_budget);
  return std::clamp(u, lo, hi);
}

namespace {
// Where the guided start's first run (u-ordered: the one expected safe) may
// stand: both runs failing must leave [u_lo, p1] within the budget
// tol·2^(R−1), both safe [p1 + 0.9 t, u_hi]. None when the bracket is too
// narrow for a pair.
std::optional<std::pair<double, double>> pair_zone(const SearchSettings& s) {
  const double sign = s.failure_side == FailureSide::Above ? 1.0 : -1.0;
  const double u_lo = std::min(sign * s.lo, sign * s.hi), u_hi = std::max(sign * s.lo, sign * s.hi);
  const double width = u_hi - u_lo, t = s.tolerance;
  if (!(width > t)) return std::nullopt;
  const int R = static_cast<int>(std::ceil(std::log2(width / t) - 1e-12));
  const double half_budget = t * std::ldexp(1.0, R - 1) * (1 - 1e-9);
  const double gap = kPairGap * t;
  const double lo_p1 = std::max(u_hi - half_budget - gap, u_lo + 1e-9 * width);
  const double hi_p1 = std::min(u_lo + half_budget, u_hi - gap - 1e-9 * width);
  if (!(lo_p1 <= hi_p1)) return std::nullopt;
  return std::make_pair(lo_p1, hi_p1);
}
}  // namespace

std::optional<std::pair<double, double>> guided_start(const SearchSettings& s, const LoadGuide& guide) {
  if (!guide.predicted_limit || !std::isfinite(*guide.predicted_limit)) return std::nullopt;
  const auto zone = pair_zone(s);
  if (!zone) return std::nullopt;
  const double sign = s.failure_side == FailureSide::Above ? 1.0 : -1.0;
  const double gap = kPairGap * s.tolerance;
  const double p1 = std::clamp(sign * *guide.predicted_limit - 0.5 * gap, zone->first, zone->second);
  return std::make_pair(sign * p1, sign * (p1 + gap));
}

std::optional<LoadGuide> load_guide(const std::vector<Observation>& same_wall) {
  for (db::Metric m : {db::Metric::EMax, db::Metric::IMax}) {
    const MetricAtLimit sep = metric_at_limit(same_wall, m);
    if (sep.value && !sep.overlap) return LoadGuide{m, *sep.value, std::nullopt};
  }
  return std::nullopt;
}

SearchStatus derive_search(const SearchSettings& s, const std::vector<Observation>& done,
                           const std::optional<LoadGuide>& guide) {
  SearchStatus out;
  // Work in u = ±x so that failure always lies at large u; map back at the end.
  const double sign = s.failure_side == FailureSide::Above ? 1.0 : -1.0;
  auto to_x = [&](double u) { return sign * u; };
  const double u_lo = std::min(sign * s.lo, sign * s.hi);
  const double u_hi = std::max(sign * s.lo, sign * s.hi);
  const double ub_lo = std::min(sign * s.bound_lo, sign * s.bound_hi);
  const double ub_hi = std::max(sign * s.bound_lo, sign * s.bound_hi);

  // The first runs: the bracket's two ends (together), or the guided
  // start's pair. A search that began with the pair has a first completed
  // run at neither end; it runs an end only when both of the pair came out
  // on the same side, or when its first run stood at the zone's edge
  // (below).
  const bool at_end = !done.empty() && (done.front().value == s.lo || done.front().value == s.hi);
  std::optional<double> a, b;            // largest safe u, smallest failing u
  double u_min = u_lo, u_max = u_hi;     // the span probed so far
  for (const Observation& o : done) {
    const double u = sign * o.value;
    u_min = std::min(u_min, u);
    u_max = std::max(u_max, u);
    if (o.failure) b = b ? std::min(*b, u) : u;
    else a = a ? std::max(*a, u) : u;
  }
  // A prediction outside the first bracket says the limit lies beyond one
  // of its ends: that end is run first, alone, and when it comes out as
  // predicted (safe below a limit above the bracket, failing above one
  // below it) the bracket is widened from it at once: the other end's
  // outcome is then implied by monotony, and bisection would have run it
  // for nothing. A first run that does not come out as predicted is
  // followed by the other end, as bisection's two ends: never more runs.
  std::optional<double> outside_end;  // u of that end
  if (guide && s.guided && guide->predicted_limit && std::isfinite(*guide->predicted_limit)) {
    const double u_pred = sign * *guide->predicted_limit;
    if (u_pred > u_hi) outside_end = u_hi;
    else if (u_pred < u_lo) outside_end = u_lo;
  }
  if (done.empty() && outside_end) {
    out.next = {to_x(*outside_end)};
    return out;
  }
  std::optional<std::pair<double, double>> pair;
  if (done.empty() && guide && s.guided) pair = guided_start(s, *guide);
  const bool started_by_pair = done.empty() ? pair.has_value() : !at_end;
  if (done.empty() && pair) {
    // One at a time: the second run of the pair is placed from the first's
    // outcome (below), so the values run are the same however many jobs
    // run at once and whenever a slot frees.
    out.next = {pair->first};
    return out;
  }
  bool other_end_implied = false;
  if (!started_by_pair && outside_end) {
    const auto it = std::find_if(done.begin(), done.end(),
                                 [&](const Observation& o) { return o.value == to_x(*outside_end); });
    if (it == done.end()) {
      out.next = {to_x(*outside_end)};
      return out;
    }
    other_end_implied = *outside_end == u_hi ? !it->failure : it->failure;
  }
  // Runs that already straddle the limit need no end of the first bracket:
  // this is where a search widened from the end nearest its prediction and
  // then lost its guide (a run's load ended the separation). Plain
  // bisection runs both ends before anything else, so it never gets here
  // with an end missing.
  const bool straddled = a && b;
  if (!started_by_pair && !other_end_implied && !straddled) {
    for (double x : {s.lo, s.hi})
      if (!seen(done, x)) out.next.push_back(x);
    if (!out.next.empty()) return out;
  }
  // The pair's second run: when the first stands at the prediction (inside
  // the zone, not pushed to its edge by the guard), the second stands 0.9 t
  // across it on the side its outcome points to, so that a good prediction
  // converges in two runs. That is the pair's second value when the first
  // came out as expected; when it did not, the partner moves to the other
  // side, and either outcome of it leaves no more than the pair did: a
  // bracket of 0.9 t, or a side of the first bracket shorter than the guard
  // allowed (pair_zone). A first run at the zone's edge says the prediction
  // lies beyond it: its partner would most likely come out the same, so the
  // far end of the bracket comes next (below). "At the prediction" is read
  // from the guide's prediction where there is one (within 0.9 t of the
  // first run); the first run itself may end the guide (its load joins the
  // wall's pool and may end the separation), and then from where the first
  // run stands: strictly inside the zone.
  if (started_by_pair && done.size() == 1) {
    const double u = sign * done.front().value, gap = kPairGap * s.tolerance;
    bool at_prediction = false;
    if (guide && guide->predicted_limit) {
      at_prediction = std::abs(sign * *guide->predicted_limit - u) <= gap;
    } else if (const auto zone = pair_zone(s)) {
      const double eps = 1e-9 * (u_hi - u_lo);
      at_prediction = u > zone->first + eps && u < zone->second - eps;
    }
    if (at_prediction) {
      out.next.push_back(to_x(std::clamp(done.front().failure ? u - gap : u + gap, u_lo, u_hi)));
      return out;
    }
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
    double next = mid;
    if (guide && s.guided) {
      auto load_at = [&](double u) -> std::optional<double> {
        for (const Observation& o : done)
          if (sign * o.value == u) return guide->metric == db::Metric::EMax ? o.e_max : o.i_max;
        return std::nullopt;
      };
      const auto la = load_at(*a), lb = load_at(*b);
      if (la && lb)
        if (const auto g = guided_point(*a, *b, *la, *lb, guide->target, s.tolerance, sign))
          if (*g > *a && *g < *b) next = *g;
    }
    out.next.push_back(to_x(next));
    return out;
  }
  // Begun by the pair, with all runs on one side: the far end of the first
  // bracket comes next, as bisection would have run it.
  if (started_by_pair && !b && !seen(done, to_x(u_hi))) {
    out.next.push_back(to_x(u_hi));
    return out;
  }
  if (started_by_pair && !a && !seen(done, to_x(u_lo))) {
    out.next.push_back(to_x(u_lo));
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
