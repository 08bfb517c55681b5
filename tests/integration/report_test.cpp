// `whipple report` end to end on a fixture store built through the db/ API:
// three threshold series with known brackets, so Ê_max,b, the .dat row
// counts and the interpolated design answer are known by hand.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#include "db/store.h"
#include "reports/report.h"
#include "support/cli.h"
#include "support/files.h"

namespace fs = std::filesystem;
using namespace whipple::db;

namespace {

using whipple::test_support::slurp;

struct Scratch {
  fs::path dir;
  Scratch() {
    dir = fs::temp_directory_path() / ("whipple_report_" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
};

using Result = whipple::test_support::CliResult;

Result cli(const fs::path& scratch, const std::vector<std::string>& args, const std::vector<std::string>& env = {}) {
  return whipple::test_support::run_whipple(scratch, args, env);
}

struct FixtureRun {
  double v;
  const char* outcome;
  double e_max;
  bool profile;
  std::optional<double> i_max = std::nullopt;  // N s/m²; absent as in older results
};
struct FixtureSeries {
  const char* key;
  const char* wall;
  double wall_t;
  double threshold, threshold_u;
  std::vector<FixtureRun> runs;
};

// Velocity searches at m = 0.011 kg/m (0.11 g/cm), shield 1.4 mm.
// S1: bracket between 3500 (NP, 0.70 MJ/m²) and 3750 (P, 0.76) -> Ê_max,b 0.73 ± 0.03;
//     its Î_max: smallest failing 470 N s/m² (3750) below the largest safe 480
//     (3500) -> Î_max,b 0.475 ± 0.005 kN s/m², OVERLAP: Ê separates, Î does not.
// S2: between 5000 (NP, 0.80) and 5500 (P, 0.84)                -> 0.82 ± 0.02.
// S3: between 3000 (NP, 0.40) and 3500 (P, 0.50), wall 2-A      -> 0.45 ± 0.05.
const std::vector<FixtureSeries> kSeries = {
    {"wall1-2mm", "1", 2e-3, 3625, 125,
     {{3000, "NP", 0.50e6, false, 400.0}, {3500, "NP", 0.70e6, true, 480.0}, {3750, "P", 0.76e6, true, 470.0},
      {4000, "P", 0.90e6, false, 520.0}}},
    {"wall1-4mm", "1", 4e-3, 5250, 250, {{4000, "NP", 0.60e6, false}, {5000, "NP", 0.80e6, false}, {5500, "P", 0.84e6, false}}},
    {"wall2A-3mm", "2-A", 3e-3, 3250, 250, {{3000, "NP", 0.40e6, false}, {3500, "P", 0.50e6, false}}},
};
constexpr int kProfileBins = 5;

void write_result_json(const fs::path& p, double peak) {
  std::ofstream f(p);
  f << "{\"status\": \"completed\", \"fluence_profile\": {\"bin_width_m\": 0.001, \"x_m\": [";
  for (int i = 0; i < kProfileBins; ++i) f << (i ? ", " : "") << (i - 2) * 1e-3;
  f << "], \"E_J_per_m2\": [";
  for (int i = 0; i < kProfileBins; ++i) f << (i ? ", " : "") << peak * (i == 2 ? 1.0 : 0.5);
  f << "]}}\n";
}

// A study record and a completed run's end, as the fixtures store them.
StudyRecord fixture_study(const char* name, const char* hash, const char* path) {
  StudyRecord st;
  st.name = name;
  st.spec_hash = hash;
  st.spec_path = path;
  st.spec_text = "study: {}";
  st.code_version = "0.1.0 (test)";
  return st;
}

RunEnd completed_end(const char* outcome, double e_max) {
  RunEnd end;
  end.completed = true;
  end.outcome = outcome;
  end.e_max = e_max;
  end.e_max_x = 0;
  end.wall_seconds = 1;
  end.code_version = "0.1.0 (test)";
  end.ended_at = "2026-01-01T00:01:00Z";
  return end;
}

void build_fixture(const fs::path& dir, const std::string& db, const std::string& variable = "velocity",
                   const std::vector<FixtureSeries>& series = kSeries) {
  Store s = Store::open(db, OpenMode::ReadWrite);
  const StudyRecord st = fixture_study("fixture", "f00dfeed", "fixture.yaml");
  const std::int64_t study = s.create_study(st);
  int ordinal = 1;
  for (const auto& fs_ : series) {
    SeriesRecord r;
    r.study_id = study;
    r.key = fs_.key;
    r.ordinal = ordinal++;
    r.kind = "threshold";
    r.wall_type = fs_.wall;
    r.wall_thickness_m = fs_.wall_t;
    r.projectile_mass_kg_per_m = 0.011;
    r.shield_thickness_m = 1.4e-3;
    r.variable = variable;
    r.bracket_lo = r.bound_lo = 2000;
    r.bracket_hi = r.bound_hi = 6000;
    r.tolerance = 250;
    r.resolution = "coarse";
    r.inputs_json = "{}";
    const std::int64_t id = s.ensure_series(r);
    int k = 0;
    for (const auto& fr : fs_.runs) {
      const fs::path rd = dir / (std::string(fs_.key) + "_" + std::to_string(k++));
      fs::create_directories(rd);
      const RunRecord run = s.start_run(id, fr.v, rd.string(), "testhost", "", "2026-01-01T00:00:00Z", st.spec_hash,
                                        "whipple simulate paper.yaml --set resolution=coarse");
      RunEnd end = completed_end(fr.outcome, fr.e_max);
      end.i_max = fr.i_max;
      if (fr.profile) {
        write_result_json(rd / "result.json", fr.e_max);
        end.result_path = (rd / "result.json").string();
      } else {
        end.result_path = (rd / "missing.json").string();  // absent: no profile drawn
      }
      s.finish_run(run.id, end, 3);
    }
  }
  for (auto r : s.series_of_study(study)) {
    for (const auto& fs_ : series)
      if (r.key == fs_.key) {
        r.state = "converged";
        r.threshold = fs_.threshold;
        r.threshold_uncertainty = fs_.threshold_u;
      }
    s.write_series_result(r);
  }
}

int data_rows(const fs::path& p) {
  std::ifstream f(p);
  std::string line;
  int n = 0;
  while (std::getline(f, line))
    if (!line.empty() && line[0] != '#') ++n;
  return n;
}

std::uint32_t be32(const std::string& s, std::size_t at) {
  return (std::uint32_t(std::uint8_t(s[at])) << 24) | (std::uint32_t(std::uint8_t(s[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(s[at + 2])) << 8) | std::uint32_t(std::uint8_t(s[at + 3]));
}

// A PNG file: its signature, then an IHDR chunk with a width and a height above zero.
void expect_valid_png(const fs::path& path) {
  const std::string png = slurp(path);
  ASSERT_GE(png.size(), 24u) << path;
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << path;
  EXPECT_EQ(png.substr(12, 4), "IHDR") << path;
  EXPECT_GT(be32(png, 16), 0u) << path;
  EXPECT_GT(be32(png, 20), 0u) << path;
}

class Report : public ::testing::Test {
 protected:
  Scratch s;
  std::string db = (s.dir / "f.db").string();
  void SetUp() override { build_fixture(s.dir, db); }
};

TEST_F(Report, WritesEveryChartWithValidImagesDataRowsAndLinks) {
  const fs::path out = s.dir / "rep";
  const Result r = cli(s.dir, {"report", "--db", db, "--out", out.string(), "--threat",
                               "velocity=4.5km/s,mass=0.11g/cm,shield=1.4mm"});
  ASSERT_EQ(r.status, 0) << r.err;
  // Expected rows per chart, counted from the fixture: one per run, one per
  // series with Ê_max,b, one per velocity limit, bins of the two profile runs.
  const std::map<std::string, int> expected = {{"emax_S1", 4}, {"emax_S2", 3}, {"emax_S3", 2},
                                               {"emax_b", 3}, {"emax_b_vs_wall", 3},
                                               {"threshold_velocity_vs_wall", 3}, {"profile_S1", 2 * kProfileBins}};
  for (const auto& [name, rows] : expected) {
    for (const char* ext : {".gp", ".dat", ".svg", ".png"}) EXPECT_TRUE(fs::exists(out / (name + ext))) << name << ext;
    EXPECT_EQ(data_rows(out / (name + ".dat")), rows) << name;
    expect_valid_png(out / (name + ".png"));
  }
  // S2 and S3 have no result file: no profile chart for them.
  EXPECT_FALSE(fs::exists(out / "profile_S2.png"));
  EXPECT_FALSE(fs::exists(out / "profile_S3.png"));
  for (const char* f : {"index.html", "report.md", "series.csv", "runs.csv"}) EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_EQ(data_rows(out / "runs.csv"), 1 + 4 + 3 + 2);  // header + runs

  // Every local link of the page resolves.
  const std::string html = slurp(out / "index.html");
  const std::regex link(R"re((?:href|src)="([^"]*)")re");
  int links = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), link); it != std::sregex_iterator(); ++it) {
    const std::string target = (*it)[1];
    ASSERT_FALSE(target.empty());
    ASSERT_EQ(target.find("://"), std::string::npos) << "not self-contained: " << target;
    ASSERT_NE(target[0], '/') << "absolute link " << target;
    EXPECT_TRUE(fs::exists(out / target)) << "broken link " << target;
    ++links;
  }
  // md + 2 CSV (and the CSVs again under the series table), and png/svg/gp/dat
  // per chart: seven charts; imax_b has one series, so it is a table row.
  EXPECT_GE(links, 3 + 7 * 4);

  // Ê_max,b is the midpoint of the bracketing Ê_max values, half the gap its uncertainty.
  const std::string md = slurp(out / "report.md");
  EXPECT_NE(md.find("| 0.73 ± 0.03 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0.82 ± 0.02 |"), std::string::npos);
  EXPECT_NE(md.find("| 0.45 ± 0.05 |"), std::string::npos);
  EXPECT_NE(html.find("0.73 ± 0.03"), std::string::npos);
  // Î_max,b beside it, with its overlap and which metric separates; S2 has no
  // Î_max (an older result): no Î_max,b, and the separation says so.
  EXPECT_NE(md.find("| 0.475 ± 0.005 (OVERLAP: Î_max does not separate P from NP) | Ê_max only |"),
            std::string::npos) << md;
  EXPECT_NE(md.find("| 0.82 ± 0.02 | — | Ê_max only (no Î_max) |"), std::string::npos) << md;
  // No check runs in the fixture: every series is marked, none is listed as checked.
  EXPECT_NE(md.find("Not checked for resolution: S1, S2, S3."), std::string::npos) << md;
  // Only S1 has an Î_max,b: a chart of one point is not drawn, its value is a row.
  EXPECT_FALSE(fs::exists(out / "imax_b.png"));
  EXPECT_NE(md.find("| imax_b | one series has Î_max,b: S1 (wall 1, 2 mm, coarse, Gr/Ep of Table 2), 0.475 ± 0.005"),
            std::string::npos) << md;
  // Nor is Figure 7's impulse twin, which has that one point on one wall.
  EXPECT_FALSE(fs::exists(out / "imax_b_vs_wall.png"));
  EXPECT_NE(md.find("| imax_b_vs_wall | wall 1, coarse, Gr/Ep of Table 2: one wall thickness, 2 mm, Î_max,b 0.475 ± "
                    "0.005 kN s/m² |"),
            std::string::npos) << md;
  std::ifstream csv(out / "series.csv");
  std::string line;
  std::getline(csv, line);
  std::getline(csv, line);  // S1
  ASSERT_EQ(line.rfind("S1,", 0), 0u) << line;
  std::vector<std::string> cells;
  std::stringstream ls(line);
  for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
  ASSERT_GE(cells.size(), 15u);
  EXPECT_NEAR(std::stod(cells[13]), 0.5 * (0.70e6 + 0.76e6), 1e-3);
  EXPECT_NEAR(std::stod(cells[14]), 0.5 * (0.76e6 - 0.70e6), 1e-3);
  // The gnuplot line of S1 is drawn at the same Ê_max,b (MJ/m²).
  EXPECT_NE(slurp(out / "emax_S1.gp").find("EB = 0.73\n"), std::string::npos);

  // Design answer, wall 1 at 4.5 km/s: limits 3625 m/s at 2 mm and 5250 m/s at
  // 4 mm; linear: t = 2 + 2 (4500-3625)/(5250-3625) = 3.077 mm; the limits'
  // uncertainties through the slope: 2/1625 mm s/m ((1-w) 125 + w 250) m/s
  // = 0.237 mm, so 3.077 mm is written to the tenth: 3.1 ± 0.2 mm.
  const double w = 875.0 / 1625.0;
  const double u = 2.0 / 1625.0 * ((1 - w) * 125 + w * 250);
  EXPECT_NEAR(2 + 2 * w, 3.077, 1e-3);
  EXPECT_NEAR(u, 0.237, 1e-3);
  // The fixture's series name no scenario: the areal mass is unknown ("—").
  EXPECT_NE(md.find("| 1 | 3.1 ± 0.2 mm | — |"), std::string::npos) << md;
  // Wall 2-A: perforated at its only thickness, 3 mm.
  EXPECT_NE(md.find("| 2-A | — | — | not covered by the study"), std::string::npos) << md;

  // Provenance from the store.
  for (const char* p : {"f00dfeed", "0.1.0 (test)", "coarse", "--set resolution=coarse", "2026-01-01T00:00:00Z",
                        "| runs | 9 (9 completed) |"})
    EXPECT_NE(md.find(p), std::string::npos) << p;
}

// A series still searching has a bracket but not yet a limit: its Ê_max,b
// (the midpoint of a bracket wider than the tolerance) stays in the series
// table, marked `searching`, and is left out of the Ê_max,b charts, whose
// captions name it. With S2 (wall 1, 4 mm) searching, the Ê_max,b chart holds
// S1 and S3 only, and no wall has two thicknesses left: the charts against
// wall thickness become rows of "Charts not drawn".
TEST_F(Report, ASeriesStillSearchingIsTabledButNotCharted) {
  {
    Store st = Store::open(db, OpenMode::ReadWrite);
    for (auto r : st.series_of_study(st.find_study("fixture")->id))
      if (r.key == "wall1-4mm") {
        r.state = "searching";
        r.threshold.reset();
        r.threshold_uncertainty.reset();
        st.write_series_result(r);
      }
  }
  const fs::path out = s.dir / "rep";
  const Result r = cli(s.dir, {"report", "--db", db, "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(data_rows(out / "emax_b.dat"), 2);
  const std::string dat = slurp(out / "emax_b.dat");
  EXPECT_NE(dat.find(" 0.73 0.03 S1 "), std::string::npos) << dat;
  EXPECT_NE(dat.find(" 0.45 0.05 S3 "), std::string::npos) << dat;
  EXPECT_EQ(dat.find(" S2 "), std::string::npos) << dat;
  EXPECT_FALSE(fs::exists(out / "emax_b_vs_wall.png"));
  EXPECT_FALSE(fs::exists(out / "threshold_velocity_vs_wall.png"));
  const std::string md = slurp(out / "report.md");
  EXPECT_NE(md.find("| searching | — | 0.82 ± 0.02 |"), std::string::npos) << md;
  EXPECT_NE(md.find("Left out while their search goes on: S2."), std::string::npos) << md;
  // The chart against wall thickness is not drawn because S2 was left out; its row says so.
  EXPECT_NE(md.find("| emax_b_vs_wall | wall 1, coarse, Gr/Ep of Table 2: one wall thickness, 2 mm, Ê_max,b 0.73 ± 0.03"),
            std::string::npos) << md;
  EXPECT_NE(md.find("Ê_max,b 0.45 ± 0.05 MJ/m². Left out while their search goes on: S2. |"), std::string::npos) << md;
}

// Figure 7's twin for the impulse: with Î_max on S2's runs too, wall 1 has
// Î_max,b at two thicknesses and the chart is drawn. S2: smallest failing
// 600 N s/m² (5500), largest safe 560 (5000) -> 0.58 ± 0.02 kN s/m²; S1 as
// in the fixture, 0.475 ± 0.005 (overlapping, drawn all the same); S3 has
// no Î_max and no point.
TEST_F(Report, ImpulseAgainstWallThicknessIsDrawnWhereAWallHasTwoThicknesses) {
  std::vector<FixtureSeries> series = kSeries;
  series[1].runs[0].i_max = 500.0;
  series[1].runs[1].i_max = 560.0;
  series[1].runs[2].i_max = 600.0;
  const std::string db2 = (s.dir / "impulse.db").string();
  build_fixture(s.dir / "impulse", db2, "velocity", series);
  const fs::path out = s.dir / "rep_impulse";
  const Result r = cli(s.dir, {"report", "--db", db2, "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(data_rows(out / "imax_b_vs_wall.dat"), 2);
  const std::string dat = slurp(out / "imax_b_vs_wall.dat");
  EXPECT_NE(dat.find("\n2 0.475 0.005\n4 0.58 0.02\n"), std::string::npos) << dat;
  expect_valid_png(out / "imax_b_vs_wall.png");
  const std::string md = slurp(out / "report.md");
  EXPECT_NE(md.find("| 0.58 ± 0.02 |"), std::string::npos) << md;
}

// A searched scenario key such as materials.gr_ep.failure.scale is text from
// the data: in the charts' titles and axis labels its underscores must stay
// underscores, not turn the next letter into a subscript (gnuplot's enhanced
// text, inside double quotes).
TEST(ReportKeyedVariable, AKeyWithUnderscoresIsDrawnAsWritten) {
  Scratch s;
  const std::string db = (s.dir / "k.db").string();
  build_fixture(s.dir, db, "materials.gr_ep.failure.scale");
  const fs::path out = s.dir / "rep";
  const Result r = cli(s.dir, {"report", "--db", db, "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* chart : {"emax_S1", "profile_S1"}) {
    const std::string svg = slurp(out / (std::string(chart) + ".svg"));
    // The series' words ("wall 1, 2 mm, coarse, ... searched") in one piece.
    EXPECT_NE(svg.find("materials.gr_ep.failure.scale searched"), std::string::npos) << chart;
  }
  // The x axis of the Ê_max chart is the key itself.
  const std::string svg = slurp(out / "emax_S1.svg");
  EXPECT_NE(svg.find(">materials.gr_ep.failure.scale<"), std::string::npos);
}

// Two studies side by side (`--compare`): the series with the same key, one
// with Table 2's laminate, one with another, point by point. Study B's wall
// 1 2 mm series is perforated at 3.5 km/s where A's is not.
TEST_F(Report, TwoStudiesSideBySideSeriesBySeries) {
  {
    Store st = Store::open(db, OpenMode::ReadWrite);
    StudyRecord b;
    b.name = "fixture-b";
    b.spec_hash = "beef";
    b.spec_path = "b.yaml";
    b.spec_text = "study: {}";
    b.code_version = "test";
    const std::int64_t study = st.create_study(b);
    SeriesRecord r;
    r.study_id = study;
    r.key = "wall1-2mm";
    r.ordinal = 1;
    r.kind = "threshold";
    r.wall_type = "1";
    r.wall_thickness_m = 2e-3;
    r.projectile_mass_kg_per_m = 0.011;
    r.shield_thickness_m = 1.4e-3;
    r.variable = "velocity";
    r.bracket_lo = r.bound_lo = 2000;
    r.bracket_hi = r.bound_hi = 6000;
    r.tolerance = 250;
    r.resolution = "coarse";
    r.inputs_json = "{\"set\": [\"wall.type=1\", \"wall.laminate=gr_ep_calibrated\"]}";
    const std::int64_t id = st.ensure_series(r);
    for (const auto& [v, outcome] : {std::pair{3000.0, "NP"}, std::pair{3500.0, "P"}}) {
      const RunRecord run = st.start_run(id, v, (s.dir / ("b" + std::to_string(int(v)))).string(), "h", "", "t", "beef", "c");
      RunEnd end;
      end.completed = true;
      end.outcome = outcome;
      end.e_max = v == 3000.0 ? 0.5e6 : 0.7e6;
      st.finish_run(run.id, end, 3);
    }
    for (auto rec : st.series_of_study(study)) {
      rec.state = "converged";
      rec.threshold = 3250;
      rec.threshold_uncertainty = 250;
      st.write_series_result(rec);
    }
  }
  const fs::path out = s.dir / "rep";
  const Result r = cli(s.dir, {"report", "--db", db, "--study", "fixture", "--compare", "fixture-b", "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string md = slurp(out / "report.md");
  // The section follows the design answer and pairs S1 with B's S1 only.
  ASSERT_NE(md.find("## Side by side"), std::string::npos) << md;
  EXPECT_LT(md.find("## Design answer"), md.find("## Side by side"));
  EXPECT_LT(md.find("## Side by side"), md.find("## Series"));
  // Thresholds 3625 ± 125 and 3250 ± 250 m/s; Ê_max,b 0.73 ± 0.03 (A) and
  // (0.5 + 0.7)/2 ± 0.1 = 0.60 ± 0.10 (B).
  EXPECT_NE(md.find("| fixture S1 | fixture-b S1 | wall.laminate: (unset) → gr_ep_calibrated; wall.type: (unset) → 1 | "
                    "3.63 ± 0.13 km/s | 3.3 ± 0.3 km/s | 0.73 ± 0.03 | 0.60 ± 0.10 |"),
            std::string::npos) << md;
  EXPECT_NE(md.find("3 km/s: NP \\| NP; 3.5 km/s: NP \\| P"), std::string::npos) << md;
  EXPECT_EQ(md.find("fixture S2 | fixture-b"), std::string::npos);
  // An unknown study to compare with: exit 2, nothing written.
  const fs::path none = s.dir / "none";
  EXPECT_EQ(cli(s.dir, {"report", "--db", db, "--study", "fixture", "--compare", "nope", "--out", none.string()}).status, 2);
  EXPECT_FALSE(fs::exists(none));
}

// The design answer from the threat's debris-only run: S1's bracket, 3.5
// (NP) and 3.75 km/s (P), has debris-only Ê_max 0.5 and 0.6 MJ/m²; the
// threat at 4 km/s brings 0.8 MJ/m² without the wall: predicted P on wall 1,
// 2 mm, as its full run at 4 km/s was.
TEST_F(Report, TheDesignAnswerSaysWhatTheThreatsDebrisOnlyRunPredicts) {
  {
    Store st = Store::open(db, OpenMode::ReadWrite);
    const std::int64_t study = st.studies().at(0).id;
    SeriesRecord r;
    r.study_id = study;
    r.key = "debris";
    r.ordinal = 9;
    r.kind = "sweep";
    r.wall_type = "none";
    r.projectile_mass_kg_per_m = 0.011;
    r.shield_thickness_m = 1.4e-3;
    r.variable = "velocity";
    r.bracket_lo = r.bound_lo = 3500;
    r.bracket_hi = r.bound_hi = 4000;
    r.resolution = "coarse";
    r.inputs_json = "{}";
    const std::int64_t id = st.ensure_series(r);
    for (const auto& [v, e] : {std::pair{3500.0, 0.5e6}, std::pair{3750.0, 0.6e6}, std::pair{4000.0, 0.8e6}}) {
      const RunRecord run = st.start_run(id, v, (s.dir / ("d" + std::to_string(int(v)))).string(), "h", "", "t", "f00dfeed", "c");
      RunEnd end;
      end.completed = true;
      end.e_max = e;
      st.finish_run(run.id, end, 3);
    }
  }
  const fs::path out = s.dir / "rep";
  ASSERT_EQ(cli(s.dir, {"report", "--db", db, "--out", out.string(), "--threat", "velocity=4km/s,mass=0.11g/cm,shield=1.4mm"})
                .status,
            0);
  const std::string md = slurp(out / "report.md");
  EXPECT_NE(md.find("- wall 1, 2 mm, coarse: P (debris-only Ê_max 0.8 MJ/m²; the wall's band 0.5 to 0.6); its full run: P"),
            std::string::npos) << md;
  EXPECT_LT(md.find("its full run: P"), md.find("## Series"));
}

TEST_F(Report, ReplacesAnExistingReportAndLeavesNoTemporaryDirectory) {
  const fs::path out = s.dir / "rep";
  fs::create_directories(out);
  std::ofstream(out / "stale.txt") << "old";
  ASSERT_EQ(cli(s.dir, {"report", "--db", db, "--study", "fixture", "--out", out.string()}).status, 0);
  EXPECT_FALSE(fs::exists(out / "stale.txt"));
  EXPECT_TRUE(fs::exists(out / "index.html"));
  for (const auto& e : fs::directory_iterator(s.dir))
    EXPECT_EQ(e.path().filename().string().find(".rep."), std::string::npos) << e.path();
}

TEST_F(Report, WithoutGnuplotExitsTwoAndWritesNothing) {
  const fs::path out = s.dir / "rep";
  const Result r = cli(s.dir, {"report", "--db", db, "--out", out.string()}, {"PATH=/nonexistent-dir"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("gnuplot"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Report, UnknownStudyExitsTwoAndWritesNothing) {
  const fs::path out = s.dir / "rep";
  const Result r = cli(s.dir, {"report", "--db", db, "--study", "nope", "--out", out.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("nope"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Report, BadThreatExitsTwoAndWritesNothing) {
  const fs::path out = s.dir / "rep";
  const Result r = cli(s.dir, {"report", "--db", db, "--out", out.string(), "--threat", "velocity=4.5mm"});
  EXPECT_EQ(r.status, 2);
  EXPECT_FALSE(fs::exists(out));
}

TEST(ReportEmpty, EmptyDatabaseExitsTwoAndWritesNothing) {
  Scratch s;
  const std::string db = (s.dir / "empty.db").string();
  { Store::open(db, OpenMode::ReadWrite); }
  const fs::path out = s.dir / "rep";
  const Result r = cli(s.dir, {"report", "--db", db, "--out", out.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no study"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// The design answer as a function: a shield-thickness search fails below its
// limit, so the margin is threat - limit(t); a wall-thickness series of the
// same impact answers directly.
TEST(DesignAnswer, ShieldLimitsInterpolateAndWallSeriesAnswerDirectly) {
  using whipple::reports::SeriesSummary;
  auto series = [](const char* wall, const char* var, double t, double lim, double u) {
    SeriesSummary s;
    s.rec.wall_type = wall;
    s.rec.variable = var;
    s.rec.ordinal = 1;
    if (std::string(var) != "wall_thickness") s.rec.wall_thickness_m = t;
    s.rec.velocity_m_per_s = 6000;
    s.rec.projectile_mass_kg_per_m = 0.011;
    if (std::string(var) != "shield_thickness") s.rec.shield_thickness_m = 1.5e-3;
    s.rec.threshold = lim;
    s.rec.threshold_uncertainty = u;
    return s;
  };
  // Wall 1: shield limits 2.0 mm at a 2 mm wall, 1.0 mm at a 6 mm wall.
  // Wall 2: a wall-thickness limit of 5 ± 0.25 mm at this impact.
  const std::vector<SeriesSummary> ss = {series("1", "shield_thickness", 2e-3, 2.0e-3, 0.1e-3),
                                         series("1", "shield_thickness", 6e-3, 1.0e-3, 0.1e-3),
                                         series("2", "wall_thickness", 0, 5e-3, 0.25e-3)};
  whipple::reports::Threat t;
  t.velocity_m_per_s = 6000;
  t.shield_thickness_m = 1.5e-3;
  const auto a = whipple::reports::design_answers(ss, t);
  ASSERT_EQ(a.size(), 2u);
  // g = 1.5 - 2.0 = -0.5 mm at 2 mm, 1.5 - 1.0 = +0.5 mm at 6 mm: halfway, 4 mm;
  // uncertainty 0.1 mm × |dt/dg| = 0.1 × 4/1 = 0.4 mm.
  EXPECT_TRUE(a[0].covered);
  EXPECT_NEAR(a[0].thickness_m, 4e-3, 1e-12);
  EXPECT_NEAR(a[0].uncertainty_m, 0.4e-3, 1e-12);
  EXPECT_TRUE(a[1].covered);
  EXPECT_DOUBLE_EQ(a[1].thickness_m, 5e-3);
  EXPECT_DOUBLE_EQ(a[1].uncertainty_m, 0.25e-3);
  // A 2.5 mm shield beats the 2.0 mm limit at the thinnest wall: only an upper bound.
  t.shield_thickness_m = 2.5e-3;
  const auto b = whipple::reports::design_answers(ss, t);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_TRUE(b[0].covered && b[0].upper_bound);
  EXPECT_DOUBLE_EQ(b[0].thickness_m, 2e-3);
  EXPECT_FALSE(b[1].covered);  // the wall-thickness series is of a 1.5 mm shield
  t.shield_thickness_m = 1.5e-3;
  // A faster threat than any series fixes matches nothing.
  t.velocity_m_per_s = 7000;
  for (const auto& x : whipple::reports::design_answers(ss, t)) EXPECT_FALSE(x.covered) << x.wall_type;
}

}  // namespace

// A Whipple-shield study (docs/whipple.md): one series per velocity searching
// projectile.diameter. The report draws the critical diameters over the JSC
// equation's curve for the shield its runs' result.json describe, and
// critical_diameter.csv holds both: at 5 km/s the template's shield has
// d_c = 3.4967 mm by the equation (tests/unit/jsc_whipple_test.cpp), so a
// simulated 3.2 ± 0.05 mm is the ratio 0.9151.
TEST(ReportWhipple, CriticalDiameterOverTheJscCurveWithBothInTheCsv) {
  Scratch s;
  const std::string db = (s.dir / "w.db").string();
  {
    Store st = Store::open(db, OpenMode::ReadWrite);
    const StudyRecord sr = fixture_study("jsc", "beef", "jsc.yaml");
    const std::int64_t study = st.create_study(sr);
    int ordinal = 1;
    for (const double v : {5000.0, 7000.0}) {
      SeriesRecord r;
      r.study_id = study;
      r.key = "jsc-" + std::to_string(int(v)) + "[search projectile.diameter]";
      r.ordinal = ordinal++;
      r.kind = "threshold";
      r.variable = "projectile.diameter";
      r.variable_unit = "mm";
      r.variable_unit_si = 1e-3;
      r.bracket_lo = r.bound_lo = 2e-3;
      r.bracket_hi = r.bound_hi = 6e-3;
      r.tolerance = 1e-4;
      r.resolution = "coarse";
      r.inputs_json = "{}";
      const std::int64_t id = st.ensure_series(r);
      for (const auto& [d, outcome] : {std::pair{3.15e-3, "NP"}, std::pair{3.25e-3, "P"}}) {
        const fs::path rd = s.dir / (std::to_string(int(v)) + "_" + outcome);
        fs::create_directories(rd);
        std::ofstream(rd / "result.json")
            << "{\"status\": \"completed\", \"whipple\": {\"velocity_m_per_s\": " << v
            << ", \"bumper_thickness_m\": 0.00127, \"standoff_m\": 0.1016, \"wall_thickness_m\": 0.00254, "
               "\"projectile_density_kg_per_m3\": 2700, \"bumper_density_kg_per_m3\": 2700, "
               "\"wall_reference_yield_Pa\": 275790280}}\n";
        const RunRecord run = st.start_run(id, d, rd.string(), "testhost", "", "2026-01-01T00:00:00Z", sr.spec_hash,
                                           "whipple simulate shot.yaml --set resolution=coarse");
        RunEnd end = completed_end(outcome, 1e5);
        end.result_path = (rd / "result.json").string();
        st.finish_run(run.id, end, 3);
      }
    }
    // 5 km/s converged; at 7 km/s the wall failed down to the lower bound,
    // 2 mm: no limit, d_c below 2 mm, 0.4029 of the equation's 4.9635 mm
    // (ρ = 2.7 g/cm³ here).
    for (auto r : st.series_of_study(study)) {
      if (r.ordinal == 1) {
        r.state = "converged";
        r.threshold = 3.2e-3;
        r.threshold_uncertainty = 0.05e-3;
      } else {
        r.state = "no_limit";
        r.bracket_fail = 2e-3;
      }
      st.write_series_result(r);
    }
  }
  const fs::path out = s.dir / "report";
  const Result r = cli(s.dir, {"report", "--db", db, "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "critical_diameter_vs_velocity.png"));
  const std::string csv = slurp(out / "critical_diameter.csv");
  EXPECT_NE(csv.find("simulated,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",5,3.2,0.05,3.4967"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",0.9151"), std::string::npos) << csv;
  EXPECT_NE(csv.find("simulated_below,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",7,2,,4.9635"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",0.40294"), std::string::npos) << csv;
  EXPECT_NE(slurp(out / "critical_diameter_vs_velocity.gp").find("fails down to"), std::string::npos);
  // The equation's curve from 1 to 9 km/s in 0.1 km/s steps.
  int jsc_rows = 0;
  for (std::size_t p = csv.find("jsc_equation,"); p != std::string::npos; p = csv.find("jsc_equation,", p + 1)) ++jsc_rows;
  EXPECT_EQ(jsc_rows, 81);
  EXPECT_NE(slurp(out / "report.md").find("critical_diameter_vs_velocity"), std::string::npos);
}
