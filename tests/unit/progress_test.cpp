// The progress line of a run: the shares of the wall time its phases took
// since the line before, computed from hand-made timings, so that a run that
// slows down shows which phase grew.
#include <gtest/gtest.h>

#include <string>

#include "study/cli/progress.h"

using whipple::solver::SimulationTimings;
using whipple::study::ProgressObserver;

TEST(ProgressPhases, SharesOfTheWallTimeLargestFirstWithTheUntimedRestAsOther) {
  SimulationTimings before, now;
  before.pairs = 10;  // what came before the last line does not count
  now.pairs = 10 + 6.0;
  now.grid = 1.0;
  now.observers = 2.0;
  now.eos = 0.01;  // 0.1 % of the wall time: left out
  // 10 s of wall time: 6 + 1 + 2 + 0.01 timed, 0.99 s untimed.
  EXPECT_EQ(ProgressObserver::phase_text(before, now, 10.0, 14.26),
            ", since last: pairs 60%, observers 20%, grid 10%, other 10%, 14.3 pairs/particle");
}

TEST(ProgressPhases, TimedPhasesLongerThanTheWallTimeAreTheirOwnWhole) {
  // Rounding can make the phases' sum exceed the measured wall time a little:
  // the shares are then of the sum, and nothing is "other".
  SimulationTimings before, now;
  now.pairs = 3.0;
  now.adapt = 1.0;
  EXPECT_EQ(ProgressObserver::phase_text(before, now, 3.9, 0), ", since last: pairs 75%, adapt 25%");
}

TEST(ProgressPhases, NothingElapsedSaysNothing) {
  SimulationTimings t;
  EXPECT_EQ(ProgressObserver::phase_text(t, t, 0.0, 0), "");
}
