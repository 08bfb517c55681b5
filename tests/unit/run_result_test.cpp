// A run's result.json as the study layer reads it (read_run_result): the
// impulse keys are taken when present and stay absent when an older result
// lacks them, never read as 0; the end reason is kept, also for a failed run;
// the input fingerprint is read, and which code versions identify a code.
#include <gtest/gtest.h>

#include <fstream>

#include "study/executors/executor.h"
#include "study/search/run_driver.h"
#include "support/files.h"

using whipple::study::read_run_result;
using whipple::test_support::ScratchDir;

namespace {
void write_result(const ScratchDir& d, const std::string& json) { std::ofstream(d.dir / "result.json") << json; }
}  // namespace

TEST(RunResult, ImpulseKeysAreReadWhenPresent) {
  ScratchDir d("whipple_run_result_new");
  write_result(d, R"({"status": "completed", "outcome": "P", "e_max_J_per_m2": 7.1e5, "e_max_x_m": 0.001,
                      "i_max_N_s_per_m2": 512.5, "i_max_x_m": -0.002, "peak_areal_power_W_per_m2": 3e12,
                      "end_reason": "perforated"})");
  const auto e = read_run_result(d.dir.string(), 0, false, 0, 1.0);
  ASSERT_TRUE(e.completed) << e.message;
  EXPECT_DOUBLE_EQ(*e.i_max, 512.5);
  EXPECT_DOUBLE_EQ(*e.i_max_x, -0.002);
  EXPECT_EQ(e.end_reason, "perforated");
}

TEST(RunResult, AnOlderResultWithoutImpulseLeavesItAbsent) {
  ScratchDir d("whipple_run_result_old");
  write_result(d, R"({"status": "completed", "outcome": "NP", "e_max_J_per_m2": 6.5e5, "e_max_x_m": 0})");
  const auto e = read_run_result(d.dir.string(), 0, false, 0, 1.0);
  ASSERT_TRUE(e.completed) << e.message;
  EXPECT_DOUBLE_EQ(*e.e_max, 6.5e5);
  EXPECT_FALSE(e.i_max.has_value());
  EXPECT_FALSE(e.i_max_x.has_value());
  EXPECT_EQ(e.end_reason, "");
}

TEST(RunResult, AFailedRunKeepsItsEndReason) {
  ScratchDir d("whipple_run_result_failed");
  write_result(d, R"({"status": "failed", "message": "step limit", "end_reason": "hard_limit"})");
  const auto e = read_run_result(d.dir.string(), 1, false, 0, 1.0);
  EXPECT_FALSE(e.completed);
  EXPECT_EQ(e.message, "step limit");
  EXPECT_EQ(e.end_reason, "hard_limit");
}

// The fingerprint of the inputs, by which a later study recognises the same
// computation (docs/studies.md "Runs already computed"); absent in older results.
TEST(RunResult, TheInputFingerprintIsReadWhenPresent) {
  ScratchDir d("whipple_run_result_fingerprint");
  write_result(d, R"({"status": "completed", "outcome": "NP", "input": {"scenario_file": "w.yaml",
                      "fingerprint": "ab12", "overrides": ["velocity=4000m/s"]}})");
  EXPECT_EQ(read_run_result(d.dir.string(), 0, false, 0, 1.0).fingerprint, "ab12");
  write_result(d, R"({"status": "completed", "outcome": "NP", "input": {"scenario_file": "w.yaml"}})");
  EXPECT_EQ(read_run_result(d.dir.string(), 0, false, 0, 1.0).fingerprint, "");
}

// Only a version that names one code lets "same-version" reuse results.
TEST(RunResult, OnlyACommittedVersionIdentifiesItsCode) {
  using whipple::study::identifies_code;
  EXPECT_TRUE(identifies_code("0.1.0 (git 64594a0)"));
  EXPECT_TRUE(identifies_code("0.1.0 (git v0.2-3-g64594a0)"));
  EXPECT_FALSE(identifies_code("0.1.0 (git 64594a0-dirty)"));  // uncommitted changes: any code
  EXPECT_FALSE(identifies_code("0.1.0 (git unknown)"));        // built outside a git checkout
  EXPECT_FALSE(identifies_code(""));
}
