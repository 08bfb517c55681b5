// The rules of db/limits.h on hand-made records: the separation rule over a
// series' stored runs (which runs count, SP as failure or not), and the
// resolution check of a series (the next preset, the bracketing pair, held
// or changed, the relative moves of Ê_max,b and Î_max,b).
#include <gtest/gtest.h>

#include "db/limits.h"

using namespace whipple::db;

namespace {

SeriesRecord series(const std::string& resolution = "coarse") {
  SeriesRecord s;
  s.id = 1;
  s.kind = "threshold";
  s.variable = "velocity";
  s.resolution = resolution;
  s.state = "converged";
  s.bracket_safe = 3500;
  s.bracket_fail = 4000;
  return s;
}

RunRecord run(double v, const std::string& outcome, double e, std::optional<double> i,
              const std::string& check = "", const std::string& state = "completed") {
  RunRecord r;
  r.series_id = 1;
  r.value = v;
  r.state = state;
  r.outcome = outcome;
  r.e_max = e;
  r.i_max = i;
  r.check_resolution = check;
  return r;
}

// The series' own runs: 3000 NP, 3500 NP, 4000 P.
const std::vector<RunRecord> kOwn = {run(3000, "NP", 0.50e6, 400.0), run(3500, "NP", 0.70e6, 460.0),
                                     run(4000, "P", 0.80e6, 520.0)};

}  // namespace

TEST(Limits, SeparateRunsCountsOnlyCompletedRunsWithAnOutcome) {
  std::vector<RunRecord> runs = kOwn;
  runs.push_back(run(3800, "P", 0.10e6, 10.0, "", "failed"));  // used up its attempts: no result
  runs.push_back(run(3900, "", 0.20e6, 20.0));                   // no wall, no side
  const Separation e = separate_runs(series(), runs, Metric::EMax);
  // Midpoint of 0.70 (largest safe) and 0.80 (smallest failing), as if the two extra runs were not there.
  EXPECT_DOUBLE_EQ(*e.value, 0.75e6);
  EXPECT_DOUBLE_EQ(*e.half_gap, 0.05e6);
  EXPECT_EQ(*e.max_safe_at, 1u);
  EXPECT_EQ(*e.min_fail_at, 2u);
  const Separation i = separate_runs(series(), runs, Metric::IMax);
  EXPECT_DOUBLE_EQ(*i.value, 490.0);  // (460 + 520) / 2
}

TEST(Limits, SpIsAFailureOnlyWhereTheSeriesSaysSo) {
  // SP at 3750 with Ê 0.72: a safe run by default (the largest safe Ê becomes
  // 0.72), a failing one with sp_is_failure (the smallest failing becomes 0.72).
  std::vector<RunRecord> runs = kOwn;
  runs.push_back(run(3750, "SP", 0.72e6, 480.0));
  SeriesRecord s = series();
  EXPECT_DOUBLE_EQ(*separate_runs(s, runs, Metric::EMax).value, 0.76e6);  // (0.72 + 0.80) / 2
  s.sp_is_failure = true;
  EXPECT_DOUBLE_EQ(*separate_runs(s, runs, Metric::EMax).value, 0.71e6);  // (0.70 + 0.72) / 2
}

TEST(Limits, NextFinerPreset) {
  EXPECT_EQ(finer_resolution("coarse"), "default");
  EXPECT_EQ(finer_resolution("default"), "fine");
  EXPECT_FALSE(finer_resolution("fine").has_value());
}

TEST(Limits, CheckStatesFromTheCheckRuns) {
  const SeriesRecord s = series();
  // No check run: not checked; the coarse pair's rule is known already.
  ResolutionCheck c = derive_check(s, kOwn, {});
  EXPECT_EQ(c.state, CheckState::NotChecked);
  EXPECT_EQ(c.resolution, "default");
  EXPECT_DOUBLE_EQ(*c.e_coarse.value, 0.75e6);  // the pair 3500 / 4000, not the 3000 run
  // One of the pair: incomplete. A check at another preset does not count.
  EXPECT_EQ(derive_check(s, kOwn, {run(3500, "NP", 0.7e6, 460.0, "default")}).state, CheckState::Incomplete);
  EXPECT_EQ(derive_check(s, kOwn, {run(3500, "NP", 0.7e6, 460.0, "fine"), run(4000, "P", 0.8e6, 520.0, "fine")}).state,
            CheckState::NotChecked);
  // A check run that used up its attempts: failed, with its message.
  RunRecord dead = run(4000, "", 0, std::nullopt, "default", "failed");
  dead.message = "non-finite density";
  c = derive_check(s, kOwn, {run(3500, "NP", 0.7e6, 460.0, "default"), dead});
  EXPECT_EQ(c.state, CheckState::Failed);
  EXPECT_EQ(c.message, "non-finite density");
  // Not converged, or already at fine: no check.
  SeriesRecord searching = s;
  searching.state = "searching";
  EXPECT_EQ(derive_check(searching, kOwn, {}).state, CheckState::NotApplicable);
  EXPECT_EQ(derive_check(series("fine"), kOwn, {}).state, CheckState::AtFinest);
}

TEST(Limits, HeldCheckMovesEachMetricByTheFinerPairsMidpoint) {
  // At default: 3500 still NP with Ê 0.74 (Î 470), 4000 still P with Ê 0.82 (Î 530).
  const ResolutionCheck c = derive_check(
      series(), kOwn, {run(3500, "NP", 0.74e6, 470.0, "default"), run(4000, "P", 0.82e6, 530.0, "default")});
  EXPECT_EQ(c.state, CheckState::Held);
  EXPECT_DOUBLE_EQ(*c.e_fine.value, 0.78e6);   // (0.74 + 0.82) / 2
  EXPECT_NEAR(*c.e_change, 0.04, 1e-12);       // 0.78 / 0.75 - 1
  EXPECT_DOUBLE_EQ(*c.i_fine.value, 500.0);    // (470 + 530) / 2
  EXPECT_NEAR(*c.i_change, 10.0 / 490.0, 1e-12);  // 500 / 490 - 1
}

TEST(Limits, ChangedCheckHasNoFinerMetricWhenASideIsLost) {
  // At default the safe value perforates: both runs fail, no safe side left.
  const ResolutionCheck c = derive_check(
      series(), kOwn, {run(3500, "P", 0.74e6, 470.0, "default"), run(4000, "P", 0.82e6, 530.0, "default")});
  EXPECT_EQ(c.state, CheckState::Changed);
  EXPECT_FALSE(c.e_fine.value.has_value());
  EXPECT_FALSE(c.e_change.has_value());
  EXPECT_FALSE(c.i_change.has_value());
  // Î absent at the finer preset (a result without it): Ê still moves, Î has no value.
  const ResolutionCheck d = derive_check(
      series(), kOwn, {run(3500, "NP", 0.74e6, std::nullopt, "default"), run(4000, "P", 0.82e6, std::nullopt, "default")});
  EXPECT_EQ(d.state, CheckState::Held);
  EXPECT_TRUE(d.e_change.has_value());
  EXPECT_FALSE(d.i_change.has_value());
  EXPECT_EQ(separating_text(d.e_fine, d.i_fine, "E", "I"), "E only (no I)");
}

TEST(Limits, ChangedCheckSaysWhichWayTheLimitMoved) {
  auto kms = [](double v) { return std::to_string(static_cast<int>(v)) + " m/s"; };
  // Velocity (failure above): both fail at default, so the limit there is below 3500.
  ResolutionCheck c = derive_check(
      series(), kOwn, {run(3500, "P", 0.74e6, 470.0, "default"), run(4000, "P", 0.82e6, 530.0, "default")});
  EXPECT_EQ(c.shift, CheckShift::BothFail);
  EXPECT_EQ(shift_text(series(), c, kms), "both fail at default: its limit there lies below 3500 m/s");
  // Both hold: above 4000.
  c = derive_check(series(), kOwn,
                   {run(3500, "NP", 0.74e6, 470.0, "default"), run(4000, "SP", 0.82e6, 530.0, "default")});
  EXPECT_EQ(c.shift, CheckShift::BothSafe);
  EXPECT_EQ(shift_text(series(), c, kms), "both hold at default: its limit there lies above 4000 m/s");
  // The pair inverted: no single crossing between them.
  c = derive_check(series(), kOwn,
                   {run(3500, "P", 0.74e6, 470.0, "default"), run(4000, "NP", 0.82e6, 530.0, "default")});
  EXPECT_EQ(c.shift, CheckShift::Inverted);
  EXPECT_EQ(shift_text(series(), c, kms),
            "the pair inverted at default (3500 m/s fails, 4000 m/s holds): not one crossing there");
  // A wall-thickness series fails below: both failing means a thicker wall.
  SeriesRecord t = series();
  t.failure_side = "below";
  t.bracket_safe = 16;
  t.bracket_fail = 8;
  const std::vector<RunRecord> own = {run(8, "P", 0.7e6, 460.0), run(16, "NP", 0.7e6, 460.0)};
  c = derive_check(t, own, {run(16, "P", 0.7e6, 460.0, "default"), run(8, "P", 0.7e6, 460.0, "default")});
  EXPECT_EQ(shift_text(t, c, kms), "both fail at default: its limit there lies above 16 m/s");
  // A held check says nothing.
  c = derive_check(series(), kOwn,
                   {run(3500, "NP", 0.74e6, 470.0, "default"), run(4000, "P", 0.82e6, 530.0, "default")});
  EXPECT_EQ(c.shift, CheckShift::None);
  EXPECT_EQ(shift_text(series(), c, kms), "");
}
