#pragma once
// The threshold search of one series, as a pure function of the runs that
// have completed: given the bracket, its bounds, the tolerance and the
// outcomes so far, it says which values to run next, or that the search has
// converged, or that there is no limit in range. Nothing is kept between
// calls, so the orchestrator derives the search state from the database
// every time and a killed study resumes exactly where it stood.
//
// Bisection keeps the invariant safe < fail (in the direction in which the
// variable makes failure likelier), so the largest safe value and the
// smallest failing value among all runs are the bracket. When the first
// bracket does not straddle the limit it is widened, doubling its span each
// step, up to the study's bounds.
//
// Load-guided placement (docs/studies.md "Fewer runs per limit"): when the
// wall's load at failure is known from other runs on the same wall (a
// LoadGuide: Ê_max,b or Î_max,b, which are properties of the wall), the next
// value inside the bracket is where the bracketing runs' loads, interpolated
// as a power law L = c x^k through them (exact for Ê ∝ V² m′ / H_d),
// reach it. The guard keeps the point where either outcome leaves a bracket
// that bisection closes in one run fewer than the present one, so the search
// never takes more runs than bisection from the same bracket, and takes
// fewer whenever the guide puts the point close to the limit.
//
// The guided start: when the guide also predicts the limit itself (from the
// loads of other series' runs on the wall, scaled to this series' impacts),
// the first two runs are the pair 0.9 tolerances apart across the predicted
// limit instead of the bracket's ends, placed so that either failed guess
// leaves a bracket that bisection closes in one run fewer: a good prediction
// converges in two runs, a wrong one costs at most what bisection would have
// (the missing end is then run, and the search goes on as above). The pair
// is run one at a time: its second run stands 0.9 tolerances across the
// first on the side the first's outcome points to (or, when the guard pushed
// the first away from the prediction, the far end is run), so the values run
// do not depend on how many jobs run at once. Which start a series took is
// read from its runs (its first completed run is at an end or not), so a
// resumed search goes on the same way. A prediction outside the first
// bracket starts instead at the end nearest it, alone; when that end comes
// out as predicted the bracket is widened from it at once, without the
// other end (implied by monotony), else the other end follows.
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include "db/limits.h"
#include "study/input/search_settings.h"

namespace whipple::study {

// The load at which the wall fails, estimated from runs on the same wall.
struct LoadGuide {
  db::Metric metric = db::Metric::EMax;
  double target = 0;  // J/m² (Ê) or N s/m² (Î)
  // The series variable where its load reaches the target, predicted from
  // other series' runs (planner.h: predicted_limit); none when they cannot.
  std::optional<double> predicted_limit;
};

// One completed run. `failure` is P (and SP when the study says SP counts).
struct Observation {
  double value = 0;
  bool failure = false;
  std::optional<double> e_max;  // J/m²
  std::optional<double> i_max;  // N s/m²; absent where the run did not record it
};

enum class SearchState { Searching, Converged, NoLimitInRange, Inconsistent };
const char* to_string(SearchState s);

struct SearchStatus {
  SearchState state = SearchState::Searching;
  std::vector<double> next;               // values to run now (may be 2 at the start)
  std::optional<double> safe, fail;       // the bracket so far
  std::optional<double> threshold, threshold_uncertainty;  // when converged
  std::string message;                    // why, for no limit in range / inconsistent
};

SearchStatus derive_search(const SearchSettings& s, const std::vector<Observation>& done,
                           const std::optional<LoadGuide>& guide = std::nullopt);

// The guide from completed runs with outcomes on one wall (any series): Ê's
// midpoint where Ê separates their P and NP, else Î's where Î does, else none.
std::optional<LoadGuide> load_guide(const std::vector<Observation>& same_wall);

// Where the guide puts the next value inside the bracket (a, b) of the
// failure-increasing coordinate u, given the loads there, clamped by the
// bisection-budget guard; nullopt when the loads cannot place it (missing,
// not increasing, or the target outside them). x = sign·u is the variable.
std::optional<double> guided_point(double a, double b, double load_a, double load_b, double target,
                                   double tolerance, double sign);

// The guided start's pair (u-ordered: the value expected safe, then the one
// expected to fail) across guide.predicted_limit, shifted as little as
// needed into the zone where either failed guess leaves at most
// tol·2^(R−1) of the first bracket (R: bisection's interior runs); none
// when there is no prediction or no such zone.
std::optional<std::pair<double, double>> guided_start(const SearchSettings& s, const LoadGuide& guide);

// A metric at the limit (Ê_max,b, Î_max,b): the midpoint between the smallest
// value of the failing runs and the largest of the safe runs, with half the
// gap as its uncertainty and the overlap flag when the metric does not
// separate the outcomes of this series (db::separate, the one home of the rule).
using MetricAtLimit = db::Separation;
MetricAtLimit metric_at_limit(const std::vector<Observation>& done, db::Metric m);

// Runs a plain bisection takes when the first bracket straddles the limit:
// the two ends, then ceil(log2((hi - lo) / tolerance)) midpoints.
int bisection_runs(const SearchSettings& s);
// The most runs the search can take, widening included: found by driving
// the search itself with synthetic thresholds across (and beyond) the bounds.
int max_search_runs(const SearchSettings& s);

// A sweep: run each value once, in order; done when all have completed.
SearchStatus derive_sweep(const std::vector<double>& values, const std::vector<Observation>& done);

}  // namespace whipple::study
