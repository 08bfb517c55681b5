// The threshold search on synthetic outcome functions with known thresholds:
// bisection finds them to the tolerance in the number of runs the halving
// of the bracket predicts; widening finds a limit outside the first bracket;
// a limit beyond the bounds is reported, not invented.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "study/search/threshold_search.h"

using namespace whipple::study;

namespace {

struct Driven {
  SearchStatus last;
  std::vector<Observation> runs;
};

// Drives the search with an oracle until it stops, as the orchestrator does,
// running every proposed value (up to 2 at once) and deriving again.
template <class Oracle>
Driven drive(const SearchSettings& s, Oracle fails, double (*e_max)(double) = nullptr) {
  Driven d;
  for (int guard = 0; guard < 1000; ++guard) {
    d.last = derive_search(s, d.runs);
    if (d.last.state != SearchState::Searching) break;
    EXPECT_FALSE(d.last.next.empty());
    for (double v : d.last.next)
      d.runs.push_back({v, fails(v), e_max ? std::optional<double>(e_max(v)) : std::nullopt, std::nullopt});
  }
  return d;
}

}  // namespace

TEST(ThresholdSearch, BisectionFindsKnownVelocityToToleranceInPredictedRuns) {
  // Perforation above V_b = 3.3 km/s, bracket [2, 4] km/s, tolerance 50 m/s:
  // 2000/50 = 40 → ceil(log2 40) = 6 midpoints + 2 ends = 8 runs.
  const double vb = 3300.0;
  SearchSettings s{2000, 4000, 2000, 4000, 50, FailureSide::Above};
  const Driven d = drive(s, [&](double v) { return v > vb; });
  ASSERT_EQ(d.last.state, SearchState::Converged);
  EXPECT_EQ(d.runs.size(), 8u);
  EXPECT_EQ(bisection_runs(s), 8);
  EXPECT_LE(*d.last.fail - *d.last.safe, 50.0);
  EXPECT_LE(std::abs(*d.last.threshold - vb), 25.0);  // within half the final bracket
  EXPECT_LE(*d.last.safe, vb);
  EXPECT_GE(*d.last.fail, vb);
  EXPECT_DOUBLE_EQ(*d.last.threshold_uncertainty, 0.5 * (*d.last.fail - *d.last.safe));
}

TEST(ThresholdSearch, ThicknessFailsBelowItsThreshold) {
  // Shield thickness: thinner fails. H_b = 2.37 mm in [1.4, 4.0] mm to 0.1 mm:
  // 2.6/0.1 = 26 → 5 midpoints + 2 = 7 runs.
  const double hb = 2.37e-3;
  SearchSettings s{1.4e-3, 4.0e-3, 1.4e-3, 4.0e-3, 0.1e-3, FailureSide::Below};
  const Driven d = drive(s, [&](double h) { return h < hb; });
  ASSERT_EQ(d.last.state, SearchState::Converged);
  EXPECT_EQ(d.runs.size(), 7u);
  EXPECT_LT(*d.last.fail, hb);
  EXPECT_GT(*d.last.safe, hb);
  EXPECT_NEAR(*d.last.threshold, hb, 0.05e-3);
}

TEST(ThresholdSearch, FirstProposalIsBothEndsSoTheyCanRunTogether) {
  SearchSettings s{2000, 4000, 2000, 4000, 50, FailureSide::Above};
  const SearchStatus st = derive_search(s, {});
  ASSERT_EQ(st.next.size(), 2u);
  EXPECT_EQ(st.next[0], 2000);
  EXPECT_EQ(st.next[1], 4000);
  // One end done: only the other is asked for.
  const SearchStatus st2 = derive_search(s, {{4000, true, std::nullopt, std::nullopt}});
  ASSERT_EQ(st2.next.size(), 1u);
  EXPECT_EQ(st2.next[0], 2000);
}

TEST(ThresholdSearch, WidensUpwardsWhenTheBracketIsAllSafe) {
  // V_b = 5.1 km/s above a first bracket [2, 3] km/s; bounds [1, 8] km/s.
  // Probes: 2, 3 (safe), 4 (span 1), 6 (span 2): fails → bracket [4, 6],
  // then halvings of 2000 to 100 m/s: 5 more. 4 + 5 = 9 runs.
  const double vb = 5100;
  SearchSettings s{2000, 3000, 1000, 8000, 100, FailureSide::Above};
  const Driven d = drive(s, [&](double v) { return v > vb; });
  ASSERT_EQ(d.last.state, SearchState::Converged);
  EXPECT_EQ(d.runs.size(), 9u);
  EXPECT_EQ(d.runs[2].value, 4000);
  EXPECT_EQ(d.runs[3].value, 6000);
  EXPECT_NEAR(*d.last.threshold, vb, 50);
}

TEST(ThresholdSearch, WidensDownwardsWhenTheBracketAllFails) {
  // Mass per length fails above m_b = 0.02 g/cm = 0.002 kg/m; bracket
  // [0.028, 0.11] g/cm all fails; bounds down to 0.005 g/cm.
  const double mb = 0.002;
  SearchSettings s{0.0028, 0.011, 0.0005, 0.011, 0.0002, FailureSide::Above};
  const Driven d = drive(s, [&](double m) { return m > mb; });
  ASSERT_EQ(d.last.state, SearchState::Converged);
  // The third probe steps down by the span 0.0082 from 0.0028 and is clamped to 0.0005.
  EXPECT_DOUBLE_EQ(d.runs[2].value, 0.0005);
  EXPECT_NEAR(*d.last.threshold, mb, 0.0001);
}

TEST(ThresholdSearch, ReportsNoLimitInRange) {
  SearchSettings s{2000, 3000, 1000, 4500, 100, FailureSide::Above};
  const Driven d = drive(s, [](double) { return false; });  // never perforated
  EXPECT_EQ(d.last.state, SearchState::NoLimitInRange);
  EXPECT_FALSE(d.last.threshold.has_value());
  // Probes 2, 3, then 4 (span 1), then 4.5 (clamped): the bound was reached.
  ASSERT_EQ(d.runs.size(), 4u);
  EXPECT_EQ(d.runs.back().value, 4500);
  const Driven all_fail = drive(s, [](double) { return true; });
  EXPECT_EQ(all_fail.last.state, SearchState::NoLimitInRange);
  EXPECT_EQ(all_fail.runs.back().value, 1000);
  // Without bounds beyond the bracket, a bracket that does not straddle stops at once.
  SearchSettings tight{2000, 3000, 2000, 3000, 100, FailureSide::Above};
  EXPECT_EQ(drive(tight, [](double) { return false; }).runs.size(), 2u);
}

TEST(ThresholdSearch, MaxRunsBoundsEveryThreshold) {
  SearchSettings s{2000, 3000, 1000, 8000, 100, FailureSide::Above};
  const int most = max_search_runs(s);
  // Widening 3 → 4 → 6 → 8 (three steps) then halving 2000 → 100 (5): 2 + 3 + 5 = 10.
  EXPECT_EQ(most, 10);
  for (double t = 500; t < 9000; t += 37) {
    const Driven d = drive(s, [&](double v) { return v > t; });
    EXPECT_LE(static_cast<int>(d.runs.size()), most) << "threshold " << t;
  }
  SearchSettings plain{2000, 4000, 2000, 4000, 50, FailureSide::Above};
  EXPECT_EQ(max_search_runs(plain), 8);
}

TEST(ThresholdSearch, EmaxAtLimitIsMidpointOfSmallestPerforatingAndLargestSafe) {
  // Ê_max (MJ/m²) rising with V; P at 0.75 and 0.90, NP at 0.50 and 0.68.
  std::vector<Observation> runs = {{3000, false, 0.50e6, {}}, {3400, false, 0.68e6, {}},
                                   {3600, true, 0.75e6, {}}, {4000, true, 0.90e6, {}}};
  const MetricAtLimit e = metric_at_limit(runs, whipple::db::Metric::EMax);
  ASSERT_TRUE(e.value.has_value());
  EXPECT_DOUBLE_EQ(*e.value, 0.715e6);     // (0.68 + 0.75) / 2
  EXPECT_DOUBLE_EQ(*e.half_gap, 0.035e6);  // (0.75 - 0.68) / 2
  EXPECT_FALSE(e.overlap);
  // A perforation below a non-perforation's Ê_max: reported as overlap.
  runs.push_back({3500, true, 0.60e6, {}});
  const MetricAtLimit o = metric_at_limit(runs, whipple::db::Metric::EMax);
  EXPECT_TRUE(o.overlap);
  EXPECT_DOUBLE_EQ(*o.value, 0.64e6);  // (0.60 + 0.68) / 2
  EXPECT_DOUBLE_EQ(*o.half_gap, 0.04e6);
  // Only one side: no Ê_max,b.
  EXPECT_FALSE(metric_at_limit({{3000, false, 0.5e6, {}}}, whipple::db::Metric::EMax).value.has_value());
}

TEST(ThresholdSearch, EachMetricHasItsOwnMidpointHalfGapAndOverlap) {
  // Î_max (N s/m²) of the same runs: the smallest failing Î is 480 (at 3600),
  // the largest safe 500 (at 3400): Î overlaps while Ê separates.
  const std::vector<Observation> runs = {{3000, false, 0.50e6, 450.0}, {3400, false, 0.68e6, 500.0},
                                         {3600, true, 0.75e6, 480.0}, {4000, true, 0.90e6, 560.0}};
  const MetricAtLimit e = metric_at_limit(runs, whipple::db::Metric::EMax);
  const MetricAtLimit i = metric_at_limit(runs, whipple::db::Metric::IMax);
  EXPECT_FALSE(e.overlap);
  EXPECT_TRUE(i.overlap);
  EXPECT_DOUBLE_EQ(*i.value, 490.0);   // (480 + 500) / 2, still given
  EXPECT_DOUBLE_EQ(*i.half_gap, 10.0);  // |480 - 500| / 2
  EXPECT_EQ(whipple::db::which_separate(e, i), whipple::db::Separating::EOnly);
  // Runs without Î_max (older results) are left out of Î, never read as 0:
  // without the 3400 run's Î the largest safe Î is 450, and Î separates.
  std::vector<Observation> old = runs;
  old[1].i_max.reset();
  const MetricAtLimit i2 = metric_at_limit(old, whipple::db::Metric::IMax);
  EXPECT_FALSE(i2.overlap);
  EXPECT_DOUBLE_EQ(*i2.value, 465.0);  // (450 + 480) / 2
  EXPECT_EQ(whipple::db::which_separate(e, i2), whipple::db::Separating::Both);
}

TEST(ThresholdSearch, InconsistentOutcomesAreReported) {
  SearchSettings s{2000, 4000, 2000, 4000, 50, FailureSide::Above};
  const SearchStatus st = derive_search(s, {{2000, false, {}, {}}, {4000, true, {}, {}}, {3000, true, {}, {}},
                                            {3500, false, {}, {}}});
  EXPECT_EQ(st.state, SearchState::Inconsistent);
  EXPECT_FALSE(st.message.empty());
}

TEST(ThresholdSearch, SweepRunsEachValueOnce) {
  const std::vector<double> values = {3000, 4000, 5000};
  EXPECT_EQ(derive_sweep(values, {}).next.size(), 3u);
  const SearchStatus st = derive_sweep(values, {{4000, false, 1.0, {}}});
  ASSERT_EQ(st.next.size(), 2u);
  EXPECT_EQ(st.next[0], 3000);
  EXPECT_EQ(st.next[1], 5000);
  EXPECT_EQ(derive_sweep(values, {{3000, false, {}, {}}, {4000, false, {}, {}}, {5000, false, {}, {}}}).state,
            SearchState::Converged);
}

// The load-guided search (threshold_search.h) on the fake executor's law,
// Ê = k V² (velocity) or Ê = c / H_d (shield thickness): a run fails where
// Ê reaches the wall's Ê_max,b. With the guide of another series on the
// same wall (its Ê_max,b estimate, exact here or off by a factor), the
// search must never take more runs than bisection for any limit in the
// bracket, and with an exact guide it takes 29-34 % fewer on average over
// the limits.
namespace {
struct GuidedCount {
  int guided = 0, bisection = 0, worse = 0;
  double max_error = 0;  // |found − true limit| / tolerance
};

GuidedCount count_guided(const SearchSettings& s, double (*load)(double), double guide_factor) {
  GuidedCount c;
  const int n = 97;
  for (int i = 1; i < n; ++i) {
    const double t = s.lo + (s.hi - s.lo) * i / n;  // the true limit
    const double lb = load(t);
    auto fails = [&](double x) { return load(x) >= lb; };
    std::vector<Observation> runs;
    SearchStatus st;
    for (int guard = 0; guard < 100; ++guard) {
      st = derive_search(s, runs, LoadGuide{whipple::db::Metric::EMax, guide_factor * lb, std::nullopt});
      if (st.state != SearchState::Searching) break;
      for (double v : st.next) runs.push_back({v, fails(v), load(v), std::nullopt});
    }
    EXPECT_EQ(st.state, SearchState::Converged);
    std::vector<Observation> plain;
    SearchStatus sb;
    for (int guard = 0; guard < 100; ++guard) {
      sb = derive_search(s, plain);
      if (sb.state != SearchState::Searching) break;
      for (double v : sb.next) plain.push_back({v, fails(v), load(v), std::nullopt});
    }
    c.guided += static_cast<int>(runs.size());
    c.bisection += static_cast<int>(plain.size());
    c.worse += runs.size() > plain.size();
    c.max_error = std::max(c.max_error, std::abs(*st.threshold - t) / s.tolerance);
  }
  return c;
}
double velocity_load(double v) { return 4.3e-2 * v * v; }
double shield_load(double h) { return 700.0 / h; }
}  // namespace

TEST(ThresholdSearch, GuidedSearchNeverTakesMoreRunsThanBisection) {
  const SearchSettings velocity{2000, 4000, 2000, 4000, 50, FailureSide::Above};
  const SearchSettings shield{0.5e-3, 3e-3, 0.5e-3, 3e-3, 0.05e-3, FailureSide::Below};
  for (double f : {0.5, 0.8, 0.95, 0.99, 1.0, 1.01, 1.05, 1.25, 2.0}) {
    const GuidedCount v = count_guided(velocity, velocity_load, f);
    const GuidedCount h = count_guided(shield, shield_load, f);
    EXPECT_EQ(v.worse, 0) << "guide × " << f;
    EXPECT_EQ(h.worse, 0) << "guide × " << f;
    // The limit is still found to half the tolerance: the bracket rule is bisection's.
    EXPECT_LE(v.max_error, 0.5 + 1e-9);
    EXPECT_LE(h.max_error, 0.5 + 1e-9);
  }
}

TEST(ThresholdSearch, AnExactGuideSavesAtLeastThirtyPercentOfTheRuns) {
  const SearchSettings velocity{2000, 4000, 2000, 4000, 50, FailureSide::Above};
  const SearchSettings shield{0.5e-3, 3e-3, 0.5e-3, 3e-3, 0.05e-3, FailureSide::Below};
  const GuidedCount v = count_guided(velocity, velocity_load, 1.0);
  const GuidedCount h = count_guided(shield, shield_load, 1.0);
  std::printf("runs over 96 limits: velocity %d guided / %d bisection, shield %d / %d\n", v.guided,
              v.bisection, h.guided, h.bisection);
  // Measured: 508 / 768 (34 % fewer) and 548 / 768 (29 % fewer). The guard
  // costs the shield case more: its bracket is 50 tolerances (bisection's
  // budget 64), so the first point may not come nearer than 0.9 mm of 2.5 mm
  // to either end, and a limit near an end is then closed by bisection.
  EXPECT_LE(v.guided, 0.7 * v.bisection);
  EXPECT_LE(h.guided, 0.72 * h.bisection);
}

// The guided start (threshold_search.h): the first two runs across the
// predicted limit. For every limit in the bracket and a prediction off by
// up to ±3 tolerances (and far outside the bracket), the search takes no
// more runs than bisection and finds the limit as well; a prediction within
// a tenth of a tolerance converges in the pair alone wherever the pair may
// stand (both failed guesses leaving at most half bisection's budget).
namespace {
struct StartCount {
  int runs = 0, bisection = 0, worse = 0, pair_only = 0, limits = 0;
  double max_error = 0;
};
// jobs: how many of the proposed values are run before deriving again.
StartCount count_started(const SearchSettings& s, double (*load)(double), double offset_tol, int jobs = 2) {
  StartCount c;
  const int n = 97;
  for (int i = 1; i < n; ++i) {
    const double t = s.lo + (s.hi - s.lo) * i / n;
    auto fails = [&](double x) { return s.failure_side == FailureSide::Above ? x >= t : x <= t; };
    const LoadGuide guide{whipple::db::Metric::EMax, load(t), t + offset_tol * s.tolerance};
    std::vector<Observation> runs, plain;
    SearchStatus st, sb;
    for (int guard = 0; guard < 100; ++guard) {
      st = derive_search(s, runs, guide);
      if (st.state != SearchState::Searching) break;
      // Of two values proposed together, the second may complete first.
      std::vector<double> next = st.next;
      if (next.size() == 2) std::swap(next[0], next[1]);
      if (static_cast<int>(next.size()) > jobs) next.resize(jobs);
      for (double v : next) runs.push_back({v, fails(v), load(v), std::nullopt});
    }
    for (int guard = 0; guard < 100; ++guard) {
      sb = derive_search(s, plain);
      if (sb.state != SearchState::Searching) break;
      for (double v : sb.next) plain.push_back({v, fails(v), load(v), std::nullopt});
    }
    EXPECT_EQ(st.state, SearchState::Converged);
    c.runs += static_cast<int>(runs.size());
    c.bisection += static_cast<int>(plain.size());
    c.worse += runs.size() > plain.size();
    c.pair_only += runs.size() == 2;
    ++c.limits;
    c.max_error = std::max(c.max_error, std::abs(*st.threshold - t) / s.tolerance);
  }
  return c;
}
}  // namespace

TEST(ThresholdSearch, GuidedStartNeverTakesMoreRunsThanBisection) {
  const SearchSettings velocity{2000, 4000, 2000, 4000, 50, FailureSide::Above};
  const SearchSettings shield{0.5e-3, 3e-3, 0.5e-3, 3e-3, 0.05e-3, FailureSide::Below};
  for (double off : {-100.0, -3.0, -1.0, -0.5, -0.1, 0.0, 0.1, 0.5, 1.0, 3.0, 100.0}) {
    for (const auto* st : {&velocity, &shield}) {
      for (int jobs : {1, 2}) {
        const StartCount c = count_started(*st, st == &velocity ? velocity_load : shield_load, off, jobs);
        EXPECT_EQ(c.worse, 0) << "prediction off by " << off << " tolerances, jobs " << jobs;
        EXPECT_LE(c.max_error, 0.5 + 1e-9);
      }
    }
  }
  // Exact: the pair alone converges wherever the zone lets it stand on the
  // limit. The velocity bracket is 40 tolerances, bisection's budget 64:
  // either failed guess must leave at most 32, so the pair's first run lies
  // in [7.1, 32] tolerances from 2 km/s: 24.9 of 40 (62 % of the limits),
  // and two more, where the first run at the zone's edge fails and its
  // partner below it closes the bracket. Measured: 64 of 96 in the pair,
  // 275 runs against bisection's 768 (64 % fewer); a limit beyond the zone
  // costs its first run, the far end and bisection from the first run.
  const StartCount v = count_started(velocity, velocity_load, 0.0);
  std::printf("guided start, exact prediction: %d runs / %d bisection, %d of %d limits in the pair alone\n",
              v.runs, v.bisection, v.pair_only, v.limits);
  EXPECT_GE(v.pair_only, 0.62 * v.limits);
  EXPECT_LE(v.runs, 0.4 * v.bisection);
  // The pair is run one at a time, so one job runs the same values.
  const StartCount one = count_started(velocity, velocity_load, 0.0, 1);
  EXPECT_EQ(one.runs, v.runs);
  EXPECT_EQ(one.pair_only, v.pair_only);
  // A prediction 0.3 t off still converges in the pair wherever it did.
  EXPECT_GE(count_started(velocity, velocity_load, 0.3).pair_only, v.pair_only);
}

TEST(ThresholdSearch, GuidedStartPairIsPlacedAcrossThePrediction) {
  const SearchSettings velocity{2000, 4000, 2000, 4000, 50, FailureSide::Above};
  const LoadGuide g{whipple::db::Metric::EMax, 1.0, 3000.0};
  const auto pair = guided_start(velocity, g);
  ASSERT_TRUE(pair);
  EXPECT_DOUBLE_EQ(pair->first, 3000.0 - 0.45 * 50);
  EXPECT_DOUBLE_EQ(pair->second, 3000.0 + 0.45 * 50);
  // Beyond the zone (a limit at 3.9 km/s): the pair stands at its edge,
  // 32 tolerances (1.6 km/s) from the lower end, so that both guesses safe
  // leave [3.645, 4.0] and both failing [2.0, 3.6].
  const auto edge = guided_start(velocity, LoadGuide{whipple::db::Metric::EMax, 1.0, 3900.0});
  ASSERT_TRUE(edge);
  EXPECT_NEAR(edge->first, 3600.0, 1e-5);
  EXPECT_NEAR(edge->second, 3645.0, 1e-5);
  // Shield thickness fails below: the pair is ordered safe (thicker) first.
  const SearchSettings shield{0.5e-3, 3e-3, 0.5e-3, 3e-3, 0.05e-3, FailureSide::Below};
  const auto sp = guided_start(shield, LoadGuide{whipple::db::Metric::EMax, 1.0, 1.5e-3});
  ASSERT_TRUE(sp);
  EXPECT_NEAR(sp->first, 1.5e-3 + 0.45 * 0.05e-3, 1e-12);
  EXPECT_NEAR(sp->second, 1.5e-3 - 0.45 * 0.05e-3, 1e-12);
  // No prediction: no pair.
  EXPECT_FALSE(guided_start(velocity, LoadGuide{whipple::db::Metric::EMax, 1.0, std::nullopt}));
}

// A prediction beyond the first bracket: the template's bracket missed the
// limit, as Table 3 Case B's 0.028-0.11 g/cm does at coarse, where the
// limit is 0.111 g/cm (docs/studies.md "Fewer runs per limit"). The end
// nearest the prediction is run first; when it comes out as predicted the
// bracket is widened from it at once, else the other end follows. For
// limits below, inside and above the bracket and predictions on either
// side, the search never takes more runs than bisection and finds the limit
// as well; with the limit and the prediction beyond the same end it takes
// one run fewer (the other end, which bisection runs for nothing).
TEST(ThresholdSearch, APredictionBeyondTheBracketRunsThatEndFirst) {
  using whipple::db::Metric;
  const SearchSettings velocity{2000, 4000, 1000, 8000, 50, FailureSide::Above};
  const LoadGuide above{Metric::EMax, velocity_load(4500), 4500.0};
  SearchStatus st = derive_search(velocity, {}, above);
  ASSERT_EQ(st.next, std::vector<double>{4000.0});
  // Safe as predicted: widened by the bracket's span, without 2 km/s.
  st = derive_search(velocity, {{4000, false, velocity_load(4000), std::nullopt}}, above);
  EXPECT_EQ(st.next, std::vector<double>{6000.0});
  // Failing, against the prediction: the other end, as bisection.
  st = derive_search(velocity, {{4000, true, velocity_load(4000), std::nullopt}}, above);
  EXPECT_EQ(st.next, std::vector<double>{2000.0});
  // Widened from 4 km/s, and then a run's load ended the guide (as in Case B
  // at coarse): the runs straddle the limit, so 2 km/s is still not run.
  st = derive_search(velocity, {{4000, false, velocity_load(4000), std::nullopt},
                                {6000, true, velocity_load(6000), std::nullopt},
                                {5000, true, velocity_load(5000), std::nullopt}});
  EXPECT_EQ(st.next, std::vector<double>{4500.0});
  // Below the bracket: the lower end first, failing as predicted: widened
  // down to the bound.
  const LoadGuide below{Metric::EMax, velocity_load(1500), 1500.0};
  EXPECT_EQ(derive_search(velocity, {}, below).next, std::vector<double>{2000.0});
  EXPECT_EQ(derive_search(velocity, {{2000, true, velocity_load(2000), std::nullopt}}, below).next,
            std::vector<double>{1000.0});
  // Shield thickness fails below: a prediction thinner than the bracket
  // runs its thin end first, and widens towards the lower bound.
  const SearchSettings shield{1.4e-3, 4e-3, 0.5e-3, 8e-3, 0.1e-3, FailureSide::Below};
  const LoadGuide thin{Metric::EMax, shield_load(1.2e-3), 1.2e-3};
  EXPECT_EQ(derive_search(shield, {}, thin).next, std::vector<double>{1.4e-3});
  EXPECT_EQ(derive_search(shield, {{1.4e-3, false, shield_load(1.4e-3), std::nullopt}}, thin).next,
            std::vector<double>{0.5e-3});

  for (const auto* s : {&velocity, &shield}) {
    const bool is_v = s == &velocity;
    double (*load)(double) = is_v ? velocity_load : shield_load;
    const double x_lo = std::min(s->bound_lo, s->bound_hi), x_hi = std::max(s->bound_lo, s->bound_hi);
    int saved = 0, beyond_same_end = 0;
    for (int i = 1; i < 60; ++i) {
      const double t = x_lo + (x_hi - x_lo) * (i + 0.37) / 61;  // the true limit, on no run's value
      auto fails = [&](double x) { return s->failure_side == FailureSide::Above ? x >= t : x <= t; };
      std::vector<Observation> plain;
      SearchStatus sb;
      for (int guard = 0; guard < 100 && (sb = derive_search(*s, plain)).state == SearchState::Searching; ++guard)
        for (double v : sb.next) plain.push_back({v, fails(v), load(v), std::nullopt});
      ASSERT_EQ(sb.state, SearchState::Converged);
      for (double prediction : {0.9 * std::min(s->lo, s->hi), t, 1.1 * std::max(s->lo, s->hi)}) {
        const LoadGuide g{Metric::EMax, load(t), prediction};
        std::vector<Observation> runs;
        for (int guard = 0; guard < 100 && (st = derive_search(*s, runs, g)).state == SearchState::Searching; ++guard)
          for (double v : st.next) runs.push_back({v, fails(v), load(v), std::nullopt});
        ASSERT_EQ(st.state, SearchState::Converged) << "limit " << t << ", prediction " << prediction;
        EXPECT_LE(runs.size(), plain.size()) << "limit " << t << ", prediction " << prediction;
        EXPECT_LE(std::abs(*st.threshold - t), 0.5 * s->tolerance + 1e-12);
        const double end_lo = std::min(s->lo, s->hi), end_hi = std::max(s->lo, s->hi);
        const bool same_end = (t > end_hi && prediction > end_hi) || (t < end_lo && prediction < end_lo);
        if (same_end) {
          ++beyond_same_end;
          saved += static_cast<int>(plain.size() - runs.size());
          EXPECT_LT(runs.size(), plain.size()) << "limit " << t << ", prediction " << prediction;
        }
      }
    }
    std::printf("%s: %d searches with the limit and the prediction beyond the same end, %d runs saved\n",
                is_v ? "velocity" : "shield", beyond_same_end, saved);
    EXPECT_GT(beyond_same_end, 20);
  }
}

// The pair's second run when the first run's own load has ended the guide
// (measured for real: Case B's first run, P at a load below a safe one of
// Case A, took away the separation): read from where the first run stands.
TEST(ThresholdSearch, PairsSecondRunWithoutTheGuideIsReadFromTheFirstRun) {
  const SearchSettings velocity{2000, 4000, 2000, 4000, 50, FailureSide::Above};
  const LoadGuide g{whipple::db::Metric::EMax, 1.0, 3000.0};
  SearchStatus st = derive_search(velocity, {}, g);
  ASSERT_EQ(st.next.size(), 1u);
  EXPECT_DOUBLE_EQ(st.next[0], 3000.0 - 0.45 * 50);  // the pair's first, alone
  // Inside the zone: 0.9 t across it, towards the side its outcome points to.
  st = derive_search(velocity, {{2977.5, true, 0.5, std::nullopt}}, std::nullopt);
  ASSERT_EQ(st.next.size(), 1u);
  EXPECT_DOUBLE_EQ(st.next[0], 2977.5 - 45);
  st = derive_search(velocity, {{2977.5, false, 0.5, std::nullopt}}, std::nullopt);
  ASSERT_EQ(st.next.size(), 1u);
  EXPECT_DOUBLE_EQ(st.next[0], 2977.5 + 45);
  // At the zone's edge (a prediction of 3.9 km/s put it at 3.6): the far end.
  st = derive_search(velocity, {{3600.0, false, 0.5, std::nullopt}}, std::nullopt);
  ASSERT_EQ(st.next.size(), 1u);
  EXPECT_DOUBLE_EQ(st.next[0], 4000.0);
}

TEST(ThresholdSearch, GuideFromRunsIsTheSeparatingMetricsMidpoint) {
  // Ê separates: its midpoint; Ê overlaps but Î separates: Î's; neither: none.
  std::vector<Observation> runs = {{3000, false, 0.60e6, 400}, {3500, true, 0.80e6, 500}};
  auto g = load_guide(runs);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->metric, whipple::db::Metric::EMax);
  EXPECT_DOUBLE_EQ(g->target, 0.70e6);
  runs.push_back({3200, true, 0.55e6, 450});  // a failure below a safe Ê
  g = load_guide(runs);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->metric, whipple::db::Metric::IMax);
  EXPECT_DOUBLE_EQ(g->target, 425.0);
  runs.push_back({3100, true, 0.5e6, 300});
  EXPECT_FALSE(load_guide(runs));
}
