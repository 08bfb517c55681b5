// Bad input to `whipple simulate`: every case exits with status 2, prints
// `FILE:LINE:COL: error: ...` at the offending node, and creates nothing.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/files.h"

namespace fs = std::filesystem;

namespace {

// Line numbers below refer to this text (line 1 is `scenario:`).
const char* kGood = R"(scenario:
  name: bad
  resolution: {spacing: 0.1 mm, h_over_dx: 1.2}
  time: {end: 1 us, output_every: 0.25 us}
  bodies:
    - name: projectile
      role: projectile
      material: aluminium
      x: [-0.5 mm, 0.5 mm]
      y: [0.05 mm, 1.05 mm]
      velocity: [0, -1 km/s]
    - name: shield
      role: shield
      material: aluminium
      x: [-1.5 mm, 1.5 mm]
      y: [-0.6 mm, 0 mm]
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) text.replace(p, from.size(), to);
  return text;
}

class BadScenario : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/whipple_bad_XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes `text` as bad.yaml, runs simulate with `extra` options and checks
  // the contract; returns stderr.
  std::string expect_rejected(const std::string& text, const std::string& position,
                              const std::string& fragment, const std::string& extra = "",
                              const std::string& reported_file = "") {
    const fs::path file = dir_ / "bad.yaml";
    std::ofstream(file) << text;
    const fs::path out = dir_ / "out";
    const std::string cmd = std::string(WHIPPLE_BINARY) + " simulate " + file.string() + " --out " +
                            out.string() + " -q --threads 1 " + extra + " 2> " + (dir_ / "err.txt").string();
    const int raw = std::system(cmd.c_str());
    std::ifstream in(dir_ / "err.txt");
    std::stringstream err;
    err << in.rdbuf();
    EXPECT_TRUE(WIFEXITED(raw));
    EXPECT_EQ(WEXITSTATUS(raw), 2) << err.str();
    const std::string where = reported_file.empty() ? file.string() : reported_file;
    EXPECT_NE(err.str().find(where + ":" + position + ": error: "), std::string::npos)
        << "expected at " << position << ":\n" << err.str();
    EXPECT_NE(err.str().find(fragment), std::string::npos) << err.str();
    EXPECT_FALSE(fs::exists(out)) << "the output directory was created";
    return err.str();
  }

  fs::path dir_;
};

}  // namespace

TEST_F(BadScenario, TheGoodTextIsGood) {
  // The cases below are each one edit away from this text, which runs.
  const fs::path file = dir_ / "good.yaml";
  std::ofstream(file) << replaced(kGood, "end: 1 us", "end: 20 ns");
  const std::string cmd = std::string(WHIPPLE_BINARY) + " simulate " + file.string() + " --out " +
                          (dir_ / "out").string() + " -q --threads 1";
  const int raw = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(raw), 0);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "result.json"));
}

TEST_F(BadScenario, WrongType) {
  expect_rejected(replaced(kGood, "time: {end: 1 us, output_every: 0.25 us}", "time: 1 us"), "4:9",
                  "expected `time` to be a mapping");
  expect_rejected(replaced(kGood, "velocity: [0, -1 km/s]", "velocity: -1 km/s"), "11:17",
                  "expected `velocity` as `[a, b]`");
}

TEST_F(BadScenario, MissingUnit) {
  expect_rejected(replaced(kGood, "end: 1 us", "end: 1"), "4:15",
                  "expected a time such as `10 us`, got `1` without a unit");
}

TEST_F(BadScenario, WrongDimension) {
  expect_rejected(replaced(kGood, "velocity: [0, -1 km/s]", "velocity: [0, -1 km]"), "11:21",
                  "expected a speed such as `4 km/s`, got `-1 km` (a length)");
}

TEST_F(BadScenario, NegativeThickness) {
  const std::string text = replaced(kGood, "      y: [-0.6 mm, 0 mm]\n",
                                    "      y: [-0.6 mm, 0 mm]\n      layers:\n"
                                    "        - {name: front, thickness: -0.3 mm}\n"
                                    "        - {name: back, thickness: 0.9 mm}\n");
  expect_rejected(text, "18:36", "`thickness` must be positive, got `-0.3 mm`");
}

TEST_F(BadScenario, UnknownMaterial) {
  expect_rejected(replaced(kGood, "material: aluminium\n      x: [-1.5", "material: aluminum\n      x: [-1.5"),
                  "14:17", "unknown material `aluminum` (did you mean `aluminium`?)");
}

TEST_F(BadScenario, OverlappingBodies) {
  expect_rejected(replaced(kGood, "y: [-0.6 mm, 0 mm]", "y: [-0.6 mm, 0.1 mm]"), "12:7",
                  "body `shield` overlaps body `projectile` (line 6)");
}

TEST_F(BadScenario, SpacingLargerThanABody) {
  expect_rejected(replaced(kGood, "spacing: 0.1 mm", "spacing: 0.8 mm"), "16:10",
                  "the particle spacing 0.8 mm is larger than body `shield` (0.6 mm thick)");
}

TEST_F(BadScenario, UnknownKey) {
  expect_rejected(replaced(kGood, "velocity: [0, -1 km/s]", "veloctiy: [0, -1 km/s]"), "11:7",
                  "unknown key `veloctiy` in body `projectile` (did you mean `velocity`?)");
}

TEST_F(BadScenario, BadSetPath) {
  expect_rejected(kGood, "6:5", "--set bodies.projectil.velocity=[0,-2km/s]: `bodies` has no entry named `projectil`",
                  "--set 'bodies.projectil.velocity=[0,-2km/s]'");
  expect_rejected(kGood, "4:9", "unknown key `ends` in `time` (did you mean `end`?) (from --set time.ends=2us)",
                  "--set time.ends=2us");
  // A bad value given by --set is reported where the value it replaced is.
  expect_rejected(kGood, "4:15", "got `2` without a unit (from --set time.end=2)", "--set time.end=2");
}

TEST_F(BadScenario, YamlSyntax) {
  expect_rejected(replaced(kGood, "x: [-0.5 mm, 0.5 mm]", "x: [-0.5 mm, 0.5 mm"), "10:8", "YAML syntax");
}

TEST_F(BadScenario, OtherChecks) {
  expect_rejected(replaced(kGood, "h_over_dx: 1.2", "h_over_dx: 2.5"), "3:44", "`h_over_dx` must lie in [1, 2]");
  expect_rejected(replaced(kGood, "scenario:", "scenaro:"), "1:1", "unknown kind of scenario `scenaro`");
  expect_rejected(std::string(kGood) + "  bonded: [[projectile, sheild]]\n", "17:25",
                  "`bonded` names no body or layer `sheild` (did you mean `shield`?)");
  expect_rejected(replaced(kGood, "role: shield", "role: target"), "13:13", "`role` must be one of");
  // A materials file with an error is reported in that file.
  std::ofstream(dir_ / "mats.yaml") << "materials:\n  aluminium:\n    specific_heat: 0.87 J/(g K)\n"
                                       "    eos: {rho0: 2.785 g/cm^3, c0: 5.33 km/s, xi: 1.338, gama: 2}\n";
  expect_rejected(replaced(kGood, "  resolution:", "  materials: mats.yaml\n  resolution:"), "4:10",
                  "the EOS of `aluminium` needs the key `gamma`", "", (dir_ / "mats.yaml").string());
}

TEST_F(BadScenario, MissingFileAndBadCommandLine) {
  const fs::path out = dir_ / "out";
  // stderr is kept: a run that does not exit 2 (a crash, a sanitizer's
  // report) shows what it printed.
  auto status = [&](const std::string& args) {
    const fs::path err = dir_ / "stderr.txt";
    const int raw = std::system((std::string(WHIPPLE_BINARY) + " " + args + " 2> " + err.string()).c_str());
    const int code = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    if (code != 2)
      ADD_FAILURE() << "whipple " << args << " exited " << code << ":\n" << whipple::test_support::slurp(err);
    return code;
  };
  EXPECT_EQ(status("simulate " + (dir_ / "none.yaml").string() + " --out " + out.string()), 2);
  std::ofstream(dir_ / "ok.yaml") << kGood;
  EXPECT_EQ(status("simulate " + (dir_ / "ok.yaml").string()), 2);  // --out is required
  EXPECT_EQ(status("simulate " + (dir_ / "ok.yaml").string() + " --out " + out.string() + " --threads -1"), 2);
  EXPECT_FALSE(fs::exists(out));
  // --out naming a file: refused, the file untouched.
  std::ofstream(dir_ / "a_file") << "keep";
  EXPECT_EQ(status("simulate " + (dir_ / "ok.yaml").string() + " --out " + (dir_ / "a_file").string()), 2);
  std::ifstream in(dir_ / "a_file");
  std::string content;
  in >> content;
  EXPECT_EQ(content, "keep");
}

// The `whipple:` kind's `adaptivity:` block (docs/whipple.md) is checked as
// the paper kind's: a merge distance at or above half the generation stretch
// would merge every new ring back into its parents.
TEST_F(BadScenario, WhippleAdaptivityParameters) {
  const std::string materials = std::string(WHIPPLE_TEST_SOURCE_DIR) + "/templates/materials.yaml";
  const std::string text =
      "whipple:\n"
      "  materials: " + materials + "\n"
      "  projectile: {diameter: 2 mm, velocity: 5 km/s, material: aluminium_6061_t6}\n"
      "  bumper: {thickness: 1.27 mm, material: aluminium_6061_t6}\n"
      "  standoff: 101.6 mm\n"
      "  wall: {thickness: 2.54 mm, material: aluminium_6061_t6}\n"
      "  resolution: coarse\n"
      "  adaptivity: {merge_distance: 1.5}\n";
  expect_rejected(text, "8:32", "`merge_distance` (1.5) must be below half of `generation_stretch` (1)");
  expect_rejected(replaced(text, "{merge_distance: 1.5}", "{interval: 0}"), "8:26",
                  "`interval` must be a positive number of steps");
}
