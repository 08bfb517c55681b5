// Study files: the paper's templates parse into the series the paper asks
// for; the matrix expands; each variable maps onto its scenario key in SI;
// the hash ignores comments but sees a changed value; and each of many kinds
// of bad file is an InputError at the right line and column, saying what
// was expected.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "study/input/input_error.h"
#include "study/search/planner.h"
#include "study/input/study_spec.h"
#include "support/files.h"

using namespace whipple::study;
namespace fs = std::filesystem;

namespace {

using whipple::test_support::slurp;

// The paper's scenario template, as the study files' scenario.
std::string paper_template() {
  return slurp(fs::path(WHIPPLE_TEST_SOURCE_DIR) / "templates" / "paper" / "wall.yaml");
}

// A scratch tree with copies of the paper's scenario template: the study
// templates' `../paper/wall.yaml`, and `scen.yaml` for the studies written
// here. A study is read against its scenario (its `set` entries and its
// values are checked by it), so the copies are the real template; the
// materials and wall types come from the source tree.
struct Tree {
  fs::path root;
  Tree() {
    root = fs::temp_directory_path() / ("whipple_spec_test_" + std::to_string(::getpid()));
    fs::create_directories(root / "studies");
    fs::create_directories(root / "paper");
    std::ofstream(root / "paper" / "wall.yaml") << paper_template();
    std::ofstream(root / "studies" / "scen.yaml") << paper_template();
  }
  ~Tree() { fs::remove_all(root); }
  StudySpec parse(const std::string& text) const {
    return parse_study(text, "t.yaml", (root / "studies").string());
  }
  StudySpec parse_template(const std::string& name) const {
    const fs::path p = fs::path(WHIPPLE_TEST_SOURCE_DIR) / "templates" / "studies" / name;
    return parse_study(slurp(p), p.string(), (root / "studies").string());
  }
};

const char* kValid = R"(study:
  name: t
  scenario: scen.yaml
  series:
    - name: a
      wall_type: 1
      wall_thickness: 16 mm
      projectile_mass: 0.11 g/cm
      shield_thickness: 1.4 mm
      search:
        variable: velocity
        bracket: [2 km/s, 4 km/s]
        tolerance: 0.05 km/s
)";

// kValid with line `line` (1-based) replaced by `with` (may be several lines,
// or empty to delete it).
std::string edit(int line, const std::string& with) {
  std::istringstream in(kValid);
  std::string l, out;
  for (int n = 1; std::getline(in, l); ++n) {
    if (n == line) {
      if (!with.empty()) out += with + "\n";
    } else {
      out += l + "\n";
    }
  }
  return out;
}
std::string append(const std::string& more) { return std::string(kValid) + more; }

}  // namespace

TEST(StudySpec, Table3CaseATemplate) {
  Tree t;
  const StudySpec s = t.parse_template("table3_case_a.yaml");
  EXPECT_EQ(s.name, "table3-case-a");
  ASSERT_EQ(s.series.size(), 1u);
  const SeriesSpec& a = s.series[0];
  EXPECT_EQ(a.wall_type, "1");
  EXPECT_DOUBLE_EQ(*a.wall_thickness, 16e-3);
  EXPECT_DOUBLE_EQ(*a.projectile_mass, 0.011);   // 0.11 g/cm = 0.011 kg/m
  EXPECT_DOUBLE_EQ(*a.shield_thickness, 1.4e-3);
  EXPECT_FALSE(a.velocity.has_value());           // searched
  EXPECT_EQ(a.variable.named, Variable::Velocity);
  EXPECT_DOUBLE_EQ(a.search.lo, 2000);            // Table 3: 2.0 - 4.0 km/s
  EXPECT_DOUBLE_EQ(a.search.hi, 4000);
  EXPECT_EQ(a.search.failure_side, FailureSide::Above);
  EXPECT_FALSE(s.sp_is_failure);                  // SP does not count by default (docs/studies.md)
  // The calibrated laminate (templates/materials.yaml), fixed by `set` and
  // named in the series key: a wall's material labels its series.
  ASSERT_EQ(a.extra_set.size(), 1u);
  EXPECT_EQ(a.extra_set[0], (std::pair<std::string, std::string>{"wall.laminate", "gr_ep_calibrated"}));
  EXPECT_EQ(a.key, "case-a[wall=1 Hr=16mm m=0.11g/cm Hd=1.4mm search velocity wall.laminate=gr_ep_calibrated]");
}

TEST(StudySpec, Table3CasesBAndCTemplates) {
  Tree t;
  const StudySpec b = t.parse_template("table3_case_b.yaml");
  ASSERT_EQ(b.series.size(), 1u);
  EXPECT_EQ(b.series[0].variable.named, Variable::ProjectileMass);
  EXPECT_DOUBLE_EQ(b.series[0].search.lo, 0.0028);  // 0.028 g/cm
  EXPECT_DOUBLE_EQ(b.series[0].search.hi, 0.011);   // 0.11 g/cm
  EXPECT_DOUBLE_EQ(*b.series[0].velocity, 4000);
  const StudySpec c = t.parse_template("table3_case_c.yaml");
  ASSERT_EQ(c.series.size(), 1u);
  EXPECT_EQ(c.series[0].variable.named, Variable::ShieldThickness);
  // Where the calibrated model's default limit lies: P behind 1.4 and 4.0 mm
  // (the paper's range), SP behind 6.6 mm (docs/paper.md §3).
  EXPECT_DOUBLE_EQ(c.series[0].search.lo, 4.0e-3);
  EXPECT_DOUBLE_EQ(c.series[0].search.hi, 6.6e-3);
  EXPECT_DOUBLE_EQ(c.series[0].search.tolerance, 0.2e-3);
  EXPECT_EQ(c.series[0].search.failure_side, FailureSide::Below);  // thicker shield protects
}

TEST(StudySpec, Figure7TemplateExpandsFiveWallTypesTimesThicknesses) {
  Tree t;
  const StudySpec s = t.parse_template("figure7.yaml");
  ASSERT_EQ(s.series.size(), 15u);  // 5 wall types × 3 thicknesses
  std::set<std::string> types, keys;
  for (const auto& x : s.series) {
    types.insert(x.wall_type);
    keys.insert(x.key);
    // Every series names the calibrated laminate (templates/materials.yaml).
    EXPECT_NE(x.key.find("wall.laminate=gr_ep_calibrated"), std::string::npos) << x.key;
  }
  EXPECT_EQ(types, (std::set<std::string>{"1", "2-A", "2-B", "3-A", "3-B"}));
  EXPECT_EQ(keys.size(), 15u);
  EXPECT_EQ(s.resolution, "coarse");
  // Last axis fastest: the first three are Type 1 at 8, 16, 24 mm.
  EXPECT_DOUBLE_EQ(*s.series[0].wall_thickness, 8e-3);
  EXPECT_DOUBLE_EQ(*s.series[2].wall_thickness, 24e-3);
  EXPECT_EQ(s.series[3].wall_type, "2-A");
}

TEST(StudySpec, DebrisOnlyComparisonTemplate) {
  Tree t;
  const StudySpec s = t.parse_template("threat_with_and_without_wall.yaml");
  ASSERT_EQ(s.series.size(), 2u);
  EXPECT_TRUE(s.series[0].debris_only());
  EXPECT_FALSE(s.series[0].wall_thickness.has_value());  // no wall, no thickness
  EXPECT_FALSE(s.series[1].debris_only());
  EXPECT_TRUE(s.series[0].sweep);
  EXPECT_EQ(s.series[0].sweep_values.size(), 5u);
}

TEST(StudySpec, OverridesMapEachVariableToItsScenarioKeyInSI) {
  Tree t;
  const StudySpec s = t.parse(kValid);
  const auto ov = run_overrides(s.series[0], 3250.0);
  const std::vector<std::string> want = {"wall.type=1", "velocity=3250m/s",
                                         "projectile.mass=0.010999999999999999kg/m",
                                         "shield.thickness=0.0014m", "wall.thickness=0.016m",
                                         "resolution=default"};
  ASSERT_EQ(ov.size(), want.size());
  EXPECT_EQ(ov[0], want[0]);
  EXPECT_EQ(ov[1], want[1]);
  EXPECT_EQ(ov[2].substr(0, 16), "projectile.mass=");
  // %.17g round-trips: the value read back is the double that was searched.
  EXPECT_DOUBLE_EQ(std::stod(ov[2].substr(16)), 0.011);
  EXPECT_EQ(ov[3], want[3]);
  EXPECT_EQ(ov[4], want[4]);
  EXPECT_EQ(ov[5], want[5]);
  // Debris only: no wall thickness is passed.
  const StudySpec d = t.parse_template("threat_with_and_without_wall.yaml");
  for (const auto& o : run_overrides(d.series[0], 3000.0)) EXPECT_NE(o.rfind("wall.thickness", 0), 0u) << o;
}

// `whipple converge` reruns a stored series from its record alone: the
// record gives back the series' run command, and only the preset changes.
TEST(StudySpec, StoredInputsGiveTheSameRunCommandWithOnlyThePresetChanged) {
  Tree t;
  const StudySpec s = t.parse(edit(3, "  scenario: scen.yaml\n  set: {sensor.bin_width: 1 mm}\n  max_attempts: 5\n"
                                      "  run_time_limit: 7200 s") +
                              "      set: {time.end: 8 us}\n");
  const SeriesSpec& series = s.series.at(0);
  const StoredInputs in = stored_inputs(to_record(s, series, 0));
  EXPECT_EQ(in.scenario, s.scenario);
  EXPECT_EQ(run_overrides(in.spec, 3250.0), run_overrides(series, 3250.0));
  // Both extra pairs, study-wide then the series', come back.
  ASSERT_EQ(in.spec.extra_set.size(), 2u);
  EXPECT_EQ(in.spec.extra_set[0].first, "sensor.bin_width");
  EXPECT_EQ(in.spec.extra_set[1].first, "time.end");
  StoredInputs finer = in;
  finer.spec.resolution = "fine";
  std::vector<std::string> want = run_overrides(series, 3250.0);
  for (auto& o : want)
    if (o == "resolution=default") o = "resolution=fine";
  EXPECT_EQ(run_overrides(finer.spec, 3250.0), want);
  // The retries and time limit come back from the stored study text.
  const RunLimits l = stored_run_limits(s.text, s.file);
  EXPECT_EQ(l.max_attempts, 5);
  EXPECT_DOUBLE_EQ(l.run_time_limit_s, 7200.0);
}

TEST(StudySpec, HashIgnoresCommentsButSeesAChangedValue) {
  Tree t;
  const std::string h = t.parse(kValid).hash;
  EXPECT_EQ(h.size(), 64u);
  EXPECT_EQ(t.parse(std::string("# a comment\n") + kValid).hash, h);
  EXPECT_NE(t.parse(edit(13, "        tolerance: 0.04 km/s")).hash, h);
  // The scenario template's text is part of it.
  std::string changed = paper_template();
  changed.replace(changed.find("name: paper-wall"), std::string("name: paper-wall").size(), "name: changed");
  std::ofstream(t.root / "studies" / "scen.yaml") << changed;
  EXPECT_NE(t.parse(kValid).hash, h);
}

TEST(StudySpec, Sha256KnownVectors) {
  // FIPS 180-2 test vectors.
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

// --- bad files --------------------------------------------------------------

struct BadCase {
  const char* what;
  std::string text;
  int line, column;      // 1-based position the error must name
  const char* expected;  // a phrase of the message
};

class BadStudy : public ::testing::TestWithParam<int> {};

std::vector<BadCase> bad_cases() {
  return {
      {"YAML syntax", edit(12, "        bracket: [2 km/s, 4 km/s"), 13, 18, "YAML syntax"},
      {"no study document", "series: []\n", 1, 1, "expected a `study:` document"},
      {"unknown study key", edit(3, "  scenario: scen.yaml\n  colour: red"), 4, 3, "unknown key `colour`"},
      {"unknown series key", edit(6, "      wall_tpye: 1"), 6, 7, "unknown key `wall_tpye`"},
      {"unknown wall type", edit(6, "      wall_type: 4-C"), 6, 18, "unknown wall type `4-C`"},
      {"negative thickness", edit(7, "      wall_thickness: -16 mm"), 7, 23, "expected a positive value"},
      {"missing unit", edit(7, "      wall_thickness: 16"), 7, 23, "without a unit"},
      {"wrong dimension", edit(7, "      wall_thickness: 16 km/s"), 7, 23, "expected a length"},
      {"empty bracket", edit(12, "        bracket: [4 km/s, 4 km/s]"), 12, 18, "empty interval"},
      {"reversed bracket", edit(12, "        bracket: [4 km/s, 2 km/s]"), 12, 18, "low < high"},
      {"bracket of one value", edit(12, "        bracket: [4 km/s]"), 12, 18, "two values"},
      {"zero tolerance", edit(13, "        tolerance: 0 km/s"), 13, 20, "tolerance > 0"},
      {"negative tolerance", edit(13, "        tolerance: -0.05 km/s"), 13, 20, "tolerance > 0"},
      {"tolerance in the wrong unit", edit(13, "        tolerance: 0.05 mm"), 13, 20, "expected a speed"},
      {"wrong type for max_attempts", edit(3, "  scenario: scen.yaml\n  max_attempts: three"), 4, 17,
       "an integer"},
      {"wrong type for sp_counts_as_failure", edit(3, "  scenario: scen.yaml\n  sp_counts_as_failure: maybe"),
       4, 25, "true or false"},
      {"series not a list", std::string(kValid).substr(0, std::string(kValid).find("  series:")) +
                                "  series: {a: 1}\n", 4, 11, "a list of series"},
      {"duplicate series", append("    - name: b\n      wall_type: 1\n      wall_thickness: 16 mm\n"
                                  "      projectile_mass: 0.11 g/cm\n      shield_thickness: 1.4 mm\n"
                                  "      search: {variable: velocity, bracket: [2 km/s, 4 km/s], tolerance: 0.05 km/s}\n"),
       14, 7, "duplicate series"},
      {"duplicate series name", append("    - name: a\n      wall_type: 2-A\n      wall_thickness: 16 mm\n"
                                       "      projectile_mass: 0.11 g/cm\n      shield_thickness: 1.4 mm\n"
                                       "      search: {variable: velocity, bracket: [2 km/s, 4 km/s], tolerance: 0.05 km/s}\n"),
       14, 13, "duplicate series name"},
      {"unknown search variable", edit(11, "        variable: speed"), 11, 19, "unknown variable `speed`"},
      {"searched variable also fixed", edit(9, "      shield_thickness: 1.4 mm\n      velocity: 3 km/s"), 10, 17,
       "searched variable"},
      {"missing fixed value", edit(8, ""), 5, 7, "expected `projectile_mass`"},
      {"bounds that do not contain the bracket",
       edit(13, "        tolerance: 0.05 km/s\n        bounds: [3 km/s, 8 km/s]"), 14, 17,
       "contain the bracket"},
      {"unknown resolution", edit(3, "  scenario: scen.yaml\n  resolution: ultra"), 4, 15, "coarse, default or fine"},
      {"scenario file missing", edit(3, "  scenario: nowhere.yaml"), 3, 13, "cannot read the scenario"},
      {"duplicate key", edit(7, "      wall_thickness: 16 mm\n      wall_thickness: 12 mm"), 8, 7,
       "duplicate key `wall_thickness`"},
      {"debris only with a threshold search", edit(6, "      wall_type: none"), 6, 18, "use `sweep`"},
      {"empty list of wall types", edit(6, "      wall_type: []"), 6, 18, "empty list"},
      {"both search and sweep", append("      sweep: {variable: velocity, values: [3 km/s]}\n"), 5, 7,
       "exactly one of"},
      {"repeated thickness in a matrix", edit(7, "      wall_thickness: [16 mm, 16 mm]"), 7, 31, "listed twice"},
  };
}

TEST(StudySpec, BadFilesNameLineColumnAndWhatWasExpected) {
  Tree t;
  const auto cases = bad_cases();
  EXPECT_GE(cases.size(), 15u);
  std::set<std::string> kinds;
  for (const auto& c : cases) {
    kinds.insert(c.what);
    SCOPED_TRACE(c.what);
    try {
      t.parse(c.text);
      ADD_FAILURE() << "accepted:\n" << c.text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "t.yaml");
      EXPECT_EQ(e.line(), c.line) << e.formatted();
      EXPECT_EQ(e.column(), c.column) << e.formatted();
      EXPECT_NE(e.message().find(c.expected), std::string::npos) << e.formatted();
    }
  }
  EXPECT_EQ(kinds.size(), cases.size());  // distinct kinds
}

TEST(StudySpec, ValidBaseFileParses) {
  Tree t;
  const StudySpec s = t.parse(kValid);
  ASSERT_EQ(s.series.size(), 1u);
  EXPECT_EQ(s.max_attempts, 3);
  EXPECT_EQ(s.series[0].resolution, "default");
}

// --- any scenario key as a variable ------------------------------------------

namespace {
// A series of the paper's scenario (the real template: a key is checked by
// reading it) whose search or sweep block is `block`.
std::string key_study(const std::string& block) {
  const std::string scenario = (fs::path(WHIPPLE_TEST_SOURCE_DIR) / "templates" / "paper" / "wall.yaml").string();
  return "study:\n  name: k\n  scenario: " + scenario +
         "\n  series:\n    - name: s\n      wall_type: 1\n      wall_thickness: 16 mm\n"
         "      projectile_mass: 0.11 g/cm\n      shield_thickness: 1.4 mm\n      velocity: 4 km/s\n" +
         block;
}
}  // namespace

// The laminate's strength scale searched as a plain number: it keeps its
// own name, fails below its limit as written, and reaches the run as the
// last --set option, in the unit the study wrote.
TEST(StudySpec, AScenarioKeyIsAVariableWithTheUnitItWasWrittenIn) {
  Tree t;
  const StudySpec s = t.parse(key_study(
      "      search:\n        variable: materials.gr_ep.failure.scale\n        failure: below\n"
      "        bracket: [0.1, 0.4]\n        tolerance: 0.01\n"));
  ASSERT_EQ(s.series.size(), 1u);
  const SeriesSpec& k = s.series[0];
  EXPECT_FALSE(k.variable.named.has_value());
  EXPECT_EQ(k.variable.name, "materials.gr_ep.failure.scale");
  EXPECT_EQ(k.variable.unit, "");
  EXPECT_EQ(k.search.failure_side, FailureSide::Below);
  EXPECT_DOUBLE_EQ(k.search.lo, 0.1);
  EXPECT_DOUBLE_EQ(k.search.tolerance, 0.01);
  const auto ov = run_overrides(k, 0.25);
  EXPECT_EQ(ov.front(), "wall.type=1");
  EXPECT_EQ(ov.back(), "materials.gr_ep.failure.scale=0.25");
  // The named values are still all passed (and read back exactly).
  EXPECT_EQ(ov[1], "velocity=4000m/s");
  EXPECT_EQ(format_value(k.variable, 0.25), "0.25");

  // A key with a dimension keeps the unit of its first value: a sweep of the
  // wall's width in mm is passed in mm and shown in mm.
  const StudySpec w = t.parse(key_study("      sweep: {variable: wall.width, values: [200 mm, 0.3 m]}\n"));
  const SeriesSpec& ws = w.series.at(0);
  EXPECT_EQ(ws.variable.unit, "mm");
  EXPECT_DOUBLE_EQ(ws.sweep_values[1], 0.3);
  EXPECT_EQ(run_overrides(ws, 0.3).back(), "wall.width=300mm");
  EXPECT_EQ(format_value(ws.variable, 0.3), "300 mm");

  // The store keeps what the series needs: the record gives the variable,
  // its unit and side back, and the run command with it.
  const whipple::db::SeriesRecord r = to_record(s, k, 0);
  EXPECT_EQ(r.variable, "materials.gr_ep.failure.scale");
  EXPECT_EQ(r.failure_side, "below");
  EXPECT_EQ(search_settings(r).failure_side, FailureSide::Below);
  // A key may change the wall itself: its runs share no wall's load.
  EXPECT_FALSE(search_settings(r).guided);
  EXPECT_EQ(run_overrides(stored_inputs(r).spec, 0.25), ov);
  const whipple::db::SeriesRecord rw = to_record(w, ws, 0);
  EXPECT_EQ(rw.variable_unit, "mm");
  EXPECT_DOUBLE_EQ(rw.variable_unit_si, 1e-3);
}

// Keys that only change when a run stops or what it writes leave the wall
// a series loads as it was, so a guide finds the limit loads of the same
// wall's series; a key that changes the laminate makes another wall.
TEST(StudySpec, KeysThatOnlyStopOrWriteLeaveTheWallTheSame) {
  Tree t;
  const std::string scenario = (fs::path(WHIPPLE_TEST_SOURCE_DIR) / "templates" / "paper" / "wall.yaml").string();
  const auto wall_of = [&](const std::string& set) {
    const StudySpec s = t.parse(
        "study:\n  name: k\n  scenario: " + scenario +
        "\n  series:\n    - name: s\n      wall_type: 1\n      wall_thickness: 16 mm\n"
        "      projectile_mass: 0.11 g/cm\n      shield_thickness: 1.4 mm\n" + set +
        "      search: {variable: velocity, bracket: [3 km/s, 5 km/s], tolerance: 0.1 km/s}\n");
    return wall_identity(to_record(s, s.series.at(0), 0));
  };
  const std::string bare = wall_of("");
  ASSERT_FALSE(bare.empty());
  EXPECT_EQ(wall_of("      set: {time.stop_on_perforation: true, time.output_every: 2 us}\n"), bare);
  EXPECT_EQ(wall_of("      set: {time.step_history_every: 1 us}\n"), bare);
  EXPECT_NE(wall_of("      set: {wall.laminate: gr_ep_calibrated}\n"), bare);
  EXPECT_NE(wall_of("      set: {time.stop_on_perforation: false, time.quiet_time: 20 us}\n"), bare);
}

// A key is checked when the study is read: the scenario itself refuses an
// unknown path, a value of the wrong dimension or out of its range, and the
// error is at the study's line and column.
TEST(StudySpec, AScenarioKeyIsCheckedWhenTheStudyIsRead) {
  Tree t;
  struct Case {
    const char* what;
    std::string block;
    const char* at;  // the error's position: this text's first occurrence in the block's last line
    const char* expected;
  };
  const std::vector<Case> cases = {
      {"unknown path", "      search: {variable: materials.gr_ep.failur.scale, failure: below, bracket: [0.1, 0.4], tolerance: 0.01}\n",
       "0.1,", "has no key `failur` (did you mean `failure`?)"},
      {"wrong dimension", "      search: {variable: materials.gr_ep.failure.scale, failure: below, bracket: [0.1 mm, 0.4 mm], tolerance: 0.01 mm}\n",
       "0.1 mm", "expected a plain number"},
      {"out of range", "      search: {variable: materials.gr_ep.failure.scale, failure: below, bracket: [-0.1, 0.4], tolerance: 0.01}\n",
       "-0.1", "must be positive"},
      {"units that disagree", "      sweep: {variable: wall.width, values: [200 mm, 3 km/s]}\n", "3 km/s",
       "in the unit of `wall.width`'s first value"},
      {"no failure side", "      search: {variable: materials.gr_ep.failure.scale, bracket: [0.1, 0.4], tolerance: 0.01}\n",
       "{", "needs `failure: above` or `failure: below`"},
      {"a named variable by its key", "      search: {variable: shield.thickness, bracket: [1 mm, 2 mm], tolerance: 0.1 mm}\n",
       "shield.", "write `variable: shield_thickness`"},
      {"a misspelt named variable", "      sweep: {variable: velocty, values: [3 km/s]}\n", "velocty",
       "did you mean `velocity`"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    try {
      t.parse(key_study(c.block));
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 11) << e.what();
      EXPECT_EQ(e.column(), static_cast<int>(c.block.find(c.at)) + 1) << e.what();
      EXPECT_NE(e.message().find(c.expected), std::string::npos) << e.what();
    }
  }
  // The key given a fixed value in `set` as well is refused (at the `set`).
  try {
    t.parse(key_study("      set: {wall.width: 300 mm}\n      sweep: {variable: wall.width, values: [200 mm]}\n"));
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 11) << e.what();
    EXPECT_NE(e.message().find("remove it from `set`"), std::string::npos) << e.what();
  }
}

// A series that searches a named variable is checked by its scenario when
// the study is read, like a scenario key: its `set` entries (a misspelt path,
// a value of the wrong dimension, at the entry's own line and column, whether
// the entry is the series' or the study's) and its values (a bound outside
// the model). Before, such a study planned cleanly and every one of its runs
// failed at its start.
TEST(StudySpec, ASetEntryIsCheckedWhenTheStudyIsRead) {
  Tree t;
  const std::string search =
      "      search: {variable: velocity, bracket: [3 km/s, 4 km/s], tolerance: 0.1 km/s}\n";
  // key_study's series with its velocity searched, not fixed: the block
  // starts at line 10.
  auto study = [](const std::string& block) {
    std::string text = key_study(block);
    text.erase(text.find("      velocity: 4 km/s\n"), std::string("      velocity: 4 km/s\n").size());
    return text;
  };
  struct Case {
    const char* what;
    std::string set_line;
    const char* at;
    const char* expected;
  };
  const std::vector<Case> cases = {
      {"misspelt key", "      set: {wall.laminate: gr_ep_calibrated, sensor.bin_widht: 1 mm}\n", "sensor",
       "did you mean `bin_width`?"},
      {"misspelt material", "      set: {materials.aluminum.damage.spall_pressure: 2.5 GPa}\n", "materials",
       "did you mean `aluminium`?"},
      {"wrong dimension", "      set: {materials.aluminium.damage.spall_pressure: 2.5 mm}\n", "materials",
       "expected a pressure"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    try {
      t.parse(study(c.set_line + search));
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 10) << e.what();
      EXPECT_EQ(e.column(), static_cast<int>(c.set_line.find(c.at)) + 1) << e.what();
      EXPECT_NE(e.message().find(c.expected), std::string::npos) << e.what();
    }
  }
  // A study-wide entry is reported where the study wrote it (line 3).
  std::string text = study(search);
  text.insert(text.find("  scenario:"), "  set: {time.stop_on_perforaton: false}\n");
  try {
    t.parse(text);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3) << e.what();
    EXPECT_EQ(e.column(), 9) << e.what();
    EXPECT_NE(e.message().find("did you mean `stop_on_perforation`?"), std::string::npos) << e.what();
  }
  // What building the bodies refuses is checked as well, without building
  // them: a wall narrower than the particle spacing, at its `set` entry; a
  // shield thinner than the spacing, fixed by the series, at the series.
  const std::string narrow = "      set: {wall.width: 0.01 mm}\n";
  try {
    t.parse(study(narrow + search));
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 10) << e.what();
    EXPECT_EQ(e.column(), static_cast<int>(narrow.find("wall.")) + 1) << e.what();
    EXPECT_NE(e.message().find("particle spacing is larger than body 'wall'"), std::string::npos) << e.what();
  }
  std::string thin = study(search);
  thin.replace(thin.find("shield_thickness: 1.4 mm"), std::string("shield_thickness: 1.4 mm").size(),
               "shield_thickness: 0.001 mm");
  try {
    t.parse(thin);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 5) << e.what();  // the series
    EXPECT_NE(e.message().find("refuses its fixed values: particle spacing is larger than body 'shield'"),
              std::string::npos) << e.what();
  }
  // A named variable's values are read by the scenario too: a bound above
  // the model's 20 km/s is refused at the bound, before any run.
  const std::string high = "      search: {variable: velocity, bracket: [3 km/s, 4 km/s], tolerance: 0.1 km/s, "
                           "bounds: [1 km/s, 25 km/s]}\n";
  try {
    t.parse(study(high));
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 10) << e.what();
    EXPECT_EQ(e.column(), static_cast<int>(high.find("25 km/s")) + 1) << e.what();
    EXPECT_NE(e.message().find("an impact velocity of 25 km/s is outside the model"), std::string::npos) << e.what();
  }
  // Entries the scenario takes pass, and reach the run.
  const StudySpec ok = t.parse(
      study("      set: {wall.laminate: gr_ep_calibrated, materials.aluminium.damage.spall_pressure: 2.5 GPa}\n" +
            search));
  const auto ov = run_overrides(ok.series.at(0), 3500.0);
  EXPECT_NE(std::find(ov.begin(), ov.end(), "materials.aluminium.damage.spall_pressure=2.5 GPa"), ov.end());
}

// A list in `set` is a matrix axis: one series per value, each named by it,
// so one study compares two laminates point by point.
TEST(StudySpec, AListInSetMakesOneSeriesPerValue) {
  Tree t;
  const StudySpec s = t.parse(key_study(
      "      set: {wall.laminate: [gr_ep, aluminium], sensor.bin_width: 1 mm}\n"
      "      search: {variable: materials.gr_ep.failure.scale, failure: below, bracket: [0.1, 0.4], tolerance: 0.01}\n"));
  ASSERT_EQ(s.series.size(), 2u);
  EXPECT_NE(s.series[0].key, s.series[1].key);
  EXPECT_NE(s.series[0].key.find("wall.laminate=gr_ep]"), std::string::npos) << s.series[0].key;
  EXPECT_NE(s.series[1].key.find("wall.laminate=aluminium]"), std::string::npos) << s.series[1].key;
  // A single value names nothing in the key: keys of studies without lists stay as they were.
  EXPECT_EQ(s.series[0].key.find("bin_width"), std::string::npos);
  const auto ov = run_overrides(s.series[1], 0.2);
  EXPECT_NE(std::find(ov.begin(), ov.end(), "wall.laminate=aluminium"), ov.end());
  EXPECT_NE(std::find(ov.begin(), ov.end(), "sensor.bin_width=1 mm"), ov.end());
}

// The calibration template: the laminate's strength scale searched at 3 and
// at 4 km/s on the paper's Type 1 16 mm wall at the default preset, to 0.01
// (5 % of a scale of 0.2); the wall fails below each limit.
TEST(StudySpec, CalibrateLaminateTemplate) {
  // Read against the real paper template: its key is checked by reading it.
  const StudySpec s = load_study(std::string(WHIPPLE_TEST_SOURCE_DIR) + "/templates/studies/calibrate_laminate.yaml");
  ASSERT_EQ(s.series.size(), 2u);
  EXPECT_DOUBLE_EQ(*s.series[0].velocity, 3000.0);
  EXPECT_DOUBLE_EQ(*s.series[1].velocity, 4000.0);
  for (const auto& k : s.series) {
    EXPECT_EQ(k.variable.name, "materials.gr_ep.failure.scale");
    EXPECT_EQ(k.search.failure_side, FailureSide::Below);
    EXPECT_DOUBLE_EQ(k.search.tolerance, 0.01);
    EXPECT_EQ(k.resolution, "default");
    EXPECT_EQ(k.wall_type, "1");
    EXPECT_DOUBLE_EQ(*k.wall_thickness, 16e-3);
  }
}

// The study's threat, for the report's design answer: read with its units,
// read back from the stored text, left out of the hash (it changes no run),
// and a bad one refused at its position.
TEST(StudySpec, TheThreatOfAStudyIsReadAndStored) {
  Tree t;
  const StudySpec q = t.parse_template("quickstart.yaml");
  ASSERT_TRUE(q.threat.has_value());
  EXPECT_DOUBLE_EQ(*q.threat->velocity, 3000.0);
  EXPECT_DOUBLE_EQ(*q.threat->projectile_mass, 0.011);
  EXPECT_DOUBLE_EQ(*q.threat->shield_thickness, 1.4e-3);
  const auto back = stored_threat(q.text, q.file);
  ASSERT_TRUE(back.has_value());
  EXPECT_DOUBLE_EQ(*back->velocity, 3000.0);
  const std::string with = edit(3, "  scenario: scen.yaml\n  threat: {velocity: 7 km/s}");
  EXPECT_EQ(t.parse(with).hash, t.parse(kValid).hash);
  EXPECT_FALSE(t.parse(kValid).threat.has_value());
  try {
    t.parse(edit(3, "  scenario: scen.yaml\n  threat: {speed: 7 km/s}"));
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 4);
    EXPECT_NE(e.message().find("unknown key `speed`"), std::string::npos) << e.what();
  }
}

// A study on a `whipple:` scenario (docs/studies.md "Whipple-shield studies"):
// its series fix scenario keys in `set` and search one; a run gets the
// resolution, the set keys and the searched key, no wall type. The paper's
// variables are refused where they are written.
TEST(StudySpec, WhippleStudySearchesAScenarioKeyWithItsSetKeys) {
  const Tree t;
  // The template itself: the study checks its keys against it.
  fs::copy_file(fs::path(WHIPPLE_TEST_SOURCE_DIR) / "templates" / "whipple" / "shot.yaml",
                t.root / "studies" / "shot.yaml", fs::copy_options::overwrite_existing);
  const char* text = R"(study:
  name: w
  scenario: shot.yaml
  resolution: coarse
  series:
    - name: v5
      set: {projectile.velocity: 5 km/s}
      search: {variable: projectile.diameter, failure: above, bracket: [2.5 mm, 5 mm], tolerance: 0.1 mm}
)";
  const StudySpec s = t.parse(text);
  EXPECT_EQ(s.scenario_kind, "whipple");
  ASSERT_EQ(s.series.size(), 1u);
  EXPECT_EQ(s.series[0].key, "v5[search projectile.diameter]");
  EXPECT_TRUE(s.series[0].wall_type.empty());
  const auto ov = run_overrides(s.series[0], 3.25e-3);
  ASSERT_EQ(ov.size(), 3u);
  EXPECT_EQ(ov[0], "resolution=coarse");
  EXPECT_EQ(ov[1], "projectile.velocity=5 km/s");
  EXPECT_EQ(ov[2], "projectile.diameter=3.25mm");

  std::string bad = text;
  bad.replace(bad.find("      set:"), 0, "      wall_type: 1\n");
  try {
    t.parse(bad);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 7);
    EXPECT_NE(e.message().find("no `wall_type`"), std::string::npos) << e.what();
  }
  bad = text;
  bad.replace(bad.find("variable: projectile.diameter, failure: above"), 45, "variable: velocity");
  try {
    t.parse(bad);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 8);
    EXPECT_NE(e.message().find("search or sweep one of its scenario keys"), std::string::npos) << e.what();
  }
}

// Every study the project ships parses where it lies, against its own
// scenario, so a template cannot drift from the scenario keys it sets.
// The default-preset JSC validation on Hong et al.'s fracture constants
// (docs/whipple.md) carries the three constants, in SI, to every run.
TEST(StudySpec, EveryShippedStudyTemplateParses) {
  const fs::path dir = fs::path(WHIPPLE_TEST_SOURCE_DIR) / "templates" / "studies";
  int parsed = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const StudySpec s = parse_study(slurp(entry.path()), entry.path().string(), dir.string());
    EXPECT_FALSE(s.series.empty());
    ++parsed;
  }
  EXPECT_GE(parsed, 10);  // the templates listed in docs/studies.md

  const fs::path hong = dir / "whipple_jsc_hong_default.yaml";
  const StudySpec s = parse_study(slurp(hong), hong.string(), dir.string());
  EXPECT_EQ(s.scenario_kind, "whipple");
  EXPECT_EQ(s.resolution, "default");
  EXPECT_TRUE(s.sp_is_failure);
  ASSERT_EQ(s.series.size(), 3u);
  const auto ov = run_overrides(s.series[1], 3.5e-3);
  const auto has = [&](const std::string& k) { return std::find(ov.begin(), ov.end(), k) != ov.end(); };
  EXPECT_TRUE(has("resolution=default"));
  EXPECT_TRUE(has("materials.aluminium_6061_t6.damage.D1=0.29"));
  EXPECT_TRUE(has("materials.aluminium_6061_t6.damage.D2=1.356"));
  EXPECT_TRUE(has("materials.aluminium_6061_t6.damage.D3=-2.567"));
  EXPECT_TRUE(has("projectile.velocity=5 km/s"));
  EXPECT_DOUBLE_EQ(s.series[1].search.lo, 3.0e-3);
  EXPECT_DOUBLE_EQ(s.series[1].search.hi, 4.0e-3);
}
