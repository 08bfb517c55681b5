// The paper's Figure 4 (section 3.2): the Type 1 Gr/Ep rear wall, H_r = 16 mm,
// behind a 1.4 mm shield, hit by 0.11 g/cm at 3 km/s is not perforated and at
// 4 km/s is perforated. With Table 2's laminate the model gives what
// docs/wall_measurements.md measured, NP at 4 km/s; `gr_ep_calibrated`, whose
// strengths templates/studies/calibrate_laminate.yaml scaled to the paper's
// two verdicts (docs/materials.md "Strength scale"), gives them. Long runs
// (10-40 min each on 2 threads), not part of ctest:
//   build/test_slow_paper_type1_test                       # all
//   build/test_slow_paper_type1_test --gtest_filter='*Table2*'
// Each run goes through `whipple simulate templates/paper/wall.yaml`, as the
// study orchestrator runs it; Ê_max, the outcome and the wall time are
// printed for the docs. WHIPPLE_SLOW_THREADS sets --threads (default 2).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "support/files.h"

namespace fs = std::filesystem;

namespace {

struct Result {
  int status = -1;
  std::string outcome;
  double e_max = NAN, e_max_x = NAN, wall_seconds = NAN, energy_error = NAN;
  long steps = 0;
  std::string json;
};

using whipple::test_support::slurp;

double number(const std::string& json, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(json, m, std::regex("\"" + key + "\": (-?[0-9.eE+-]+)"))) return NAN;
  return std::stod(m[1]);
}

// Runs the paper configuration with `sets` (space-separated --set options).
Result run_paper(const std::string& label, const std::string& sets) {
  const char* th = std::getenv("WHIPPLE_SLOW_THREADS");
  const std::string threads = th ? th : "2";
  const fs::path out = fs::temp_directory_path() / ("whipple_slow_" + label);
  fs::remove_all(out);
  const std::string cmd = std::string(WHIPPLE_BINARY) + " simulate " + WHIPPLE_TEST_SOURCE_DIR +
                          "/templates/paper/wall.yaml " + sets + " --threads " + threads +
                          " --quiet --out " + out.string();
  const int raw = std::system(cmd.c_str());
  Result r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.json = slurp(out / "result.json");
  std::smatch m;
  if (std::regex_search(r.json, m, std::regex("\"outcome\": \"([A-Z]+)\""))) r.outcome = m[1];
  r.e_max = number(r.json, "e_max_J_per_m2");
  r.e_max_x = number(r.json, "e_max_x_m");
  r.wall_seconds = number(r.json, "wall_seconds");
  r.energy_error = number(r.json, "energy_relative_error");
  r.steps = static_cast<long>(number(r.json, "steps"));
  std::printf("[paper] %-28s outcome %-2s  E_max %.4g MJ/m^2 at x = %+.1f mm  steps %ld  wall %.0f s  "
              "energy error %.2g  (%s)\n",
              label.c_str(), r.outcome.c_str(), r.e_max * 1e-6, r.e_max_x * 1e3, r.steps, r.wall_seconds,
              r.energy_error, out.c_str());
  std::fflush(stdout);
  return r;
}

const std::string kType1 = "--set wall.type=1 --set wall.thickness=16mm --set projectile.mass=0.11g/cm "
                           "--set shield.thickness=1.4mm";

}  // namespace

// Table 2's laminate at default, as measured (docs/wall_measurements.md
// "With the wall: default"): the 4 km/s shot settled NP at 152 µs under the
// 10 µs calm, its wall cracked but with no hole; under the 30 µs calm
// (docs/walls.md "End time") it settles NP at 237.8 µs, never cracked
// through, Ê_max 0.4346 MJ/m² (2026-12-24, one thread, 2 221 s). This is
// where the model departs from the paper, and why the calibrated laminate
// exists.
TEST(PaperType1, Table2LaminateNotPerforatedAt4kms) {
  const Result r = run_paper("table2_4kms_default", kType1 + " --set velocity=4km/s --set resolution=default");
  ASSERT_EQ(r.status, 0);
  EXPECT_EQ(r.outcome, "NP");
  EXPECT_NE(r.json.find("\"reason\": \"settled\""), std::string::npos) << "the verdict settled";
}

// The calibrated laminate at default gives the paper's Figure 4: not
// perforated at 3 km/s, perforated at 4 km/s. These are the calibration's own
// runs at scale 0.2125 (gr_ep_calibrated reproduces them bit for bit): at
// 3 km/s SP, first seen at 148 µs, to the 448 µs hard limit with no hole; at
// 4 km/s P, first seen at 140 µs, stopped at 207 µs. SP counts as safe, as in
// the paper's two classes.
TEST(PaperType1, CalibratedLaminateNotPerforatedAt3kms) {
  const Result r = run_paper("calibrated_3kms_default", kType1 + " --set velocity=3km/s --set resolution=default "
                                                                 "--set wall.laminate=gr_ep_calibrated");
  ASSERT_EQ(r.status, 0);
  EXPECT_NE(r.outcome, "P");
  EXPECT_FALSE(r.outcome.empty());
}

TEST(PaperType1, CalibratedLaminatePerforatedAt4kms) {
  const Result r = run_paper("calibrated_4kms_default", kType1 + " --set velocity=4km/s --set resolution=default "
                                                                 "--set wall.laminate=gr_ep_calibrated");
  ASSERT_EQ(r.status, 0);
  EXPECT_EQ(r.outcome, "P");
  EXPECT_NE(r.json.find("\"reason\": \"perforated\""), std::string::npos) << "stopped as perforated";
}

// Ê_max at 4 km/s from coarse to default to fine, debris only (no wall: the
// free-flight flux on the sensor line, cheap even at fine), over the default
// 40 mm averaging width, which was chosen as the narrowest window meeting
// both goals of docs/wall_measurements.md "Ê and Î against resolution":
// default within 10 % of fine and coarse within 20 % (measured 0.700 /
// 0.645 / 0.671 MJ/m²). The total energy crossed sums all particles and
// barely depends on resolution (52-57 kJ/m across the presets). With a wall,
// debris thrown back from the face meets the debris still arriving above the
// line and slows it, so the wall receives less: at coarse the with-wall run's
// total energy crossed must not exceed the debris-only one (1 % for the
// rare particle that crosses twice).
TEST(PaperType1, EmaxResolutionAt4kms) {
  double e[3], total[3];
  const char* res[3] = {"coarse", "default", "fine"};
  for (int k = 0; k < 3; ++k) {
    const Result r = run_paper(std::string("debris_4kms_") + res[k],
                               kType1 + " --set velocity=4km/s --set wall.type=none --set resolution=" + res[k]);
    ASSERT_EQ(r.status, 0);
    e[k] = r.e_max;
    total[k] = number(r.json, "energy_crossed_J_per_m");
  }
  std::printf("[paper] E_max at 4 km/s (debris only): coarse %.4g, default %.4g, fine %.4g MJ/m^2; "
              "energy crossed %.4g / %.4g / %.4g kJ/m\n",
              e[0] * 1e-6, e[1] * 1e-6, e[2] * 1e-6, total[0] * 1e-3, total[1] * 1e-3, total[2] * 1e-3);
  EXPECT_NEAR(total[2], total[1], 0.15 * total[1]);
  EXPECT_NEAR(total[1], total[0], 0.15 * total[1]);
  EXPECT_NEAR(e[1], e[2], 0.10 * e[2]) << "default within 10 % of fine";
  EXPECT_NEAR(e[0], e[2], 0.20 * e[2]) << "coarse within 20 % of fine";
  const Result wall = run_paper("type1_4kms_coarse", kType1 + " --set velocity=4km/s --set resolution=coarse");
  const double wall_total = number(wall.json, "energy_crossed_J_per_m");
  std::printf("[paper] coarse with the wall: E_max %.4g MJ/m^2, energy crossed %.4g kJ/m\n", wall.e_max * 1e-6,
              wall_total * 1e-3);
  EXPECT_LE(wall_total, 1.01 * total[0]);
}

// The graded far field is a shortcut: at coarse resolution the preset's wall
// (spacing doubling band by band to 8× the core's beyond ±20 mm) and a wall
// coarsened only once (2×, `max_wall_spacing` 1 mm) give the same outcome and
// Ê_max within 5 %. (At default the two gave the same Ê_max to 8 digits and
// the same core-ply failure counts within 1 %: docs/walls.md.)
TEST(PaperType1, GradedWallLeavesTheResultUnchanged) {
  for (const char* v : {"3km/s", "4km/s"}) {
    const std::string base = kType1 + " --set velocity=" + v;
    const Result graded = run_paper(std::string("graded_") + v[0], base + " --set resolution=coarse");
    const Result once = run_paper(std::string("graded2x_") + v[0],
                                  base + " --set 'resolution={base: coarse, max_wall_spacing: 1 mm}'");
    ASSERT_EQ(graded.status, 0);
    ASSERT_EQ(once.status, 0);
    EXPECT_EQ(graded.outcome, once.outcome) << v;
    EXPECT_NEAR(graded.e_max, once.e_max, 0.05 * once.e_max) << v;
    std::printf("[paper] %s coarse: graded 8x %s %.4g MJ/m^2 (%.0f s), graded 2x %s %.4g MJ/m^2 (%.0f s)\n", v,
                graded.outcome.c_str(), graded.e_max * 1e-6, graded.wall_seconds, once.outcome.c_str(),
                once.e_max * 1e-6, once.wall_seconds);
  }
}
