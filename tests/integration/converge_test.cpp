// `whipple converge` and `whipple run --converge` end to end with the testing
// executor's synthetic law: the bracketing pair of each converged series runs
// again at the next finer preset (WHIPPLE_FAKE_REFINE_GAIN = 0.05 scales Ê_max
// and Î_max by 1.05 per preset finer than coarse), a series at fine is left
// unchecked, the check runs never enter the series' search, a converge killed
// with SIGKILL resumes without rerunning a finished check, bad input changes
// nothing, the report lists the checks, and `--dry-run` lists what would
// run and prices it without writing.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "db/store.h"
#include "study/executors/executor.h"
#include "support/cli.h"
#include "support/files.h"

namespace fs = std::filesystem;
using whipple::db::OpenMode;
using whipple::db::RunKind;
using whipple::db::RunRecord;
using whipple::db::Store;
using whipple::study::FakeLaw;
using whipple::test_support::run_whipple;
using whipple::test_support::slurp;

namespace {

const fs::path kData = fs::path(WHIPPLE_TEST_SOURCE_DIR) / "tests" / "integration" / "data";
const std::string kStudy = (kData / "study_converge.yaml").string();
const std::string kGain = "WHIPPLE_FAKE_REFINE_GAIN=0.05";

struct Scratch : whipple::test_support::ScratchDir {
  explicit Scratch(const std::string& tag) : ScratchDir("whipple_converge_" + tag) {}
  std::string db() const { return (dir / "s.db").string(); }
};

// The study run to its end (with the gain, so the default-preset series sees it too).
void run_study(const Scratch& s) {
  const auto r = run_whipple(s.dir, {"run", kStudy, "--db", s.db(), "--executor", "fake", "--quiet"}, {kGain});
  ASSERT_EQ(r.status, 0) << r.out << r.err;
}

// Series by name (a, t, f): the key starts with it.
std::map<std::string, whipple::db::SeriesRecord> series_by_name(Store& st) {
  std::map<std::string, whipple::db::SeriesRecord> out;
  for (const auto& s : st.series_of_study(st.studies().at(0).id)) out[s.key.substr(0, 1)] = s;
  return out;
}

const RunRecord* at(const std::vector<RunRecord>& runs, double v) {
  for (const auto& r : runs)
    if (std::abs(r.value - v) < 1e-12) return &r;
  return nullptr;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  return p == std::string::npos ? text : text.replace(p, from.size(), to);
}

// One cell of series.csv (no quoted commas in the fixture's columns used here).
std::string csv_cell(const fs::path& csv, const std::string& label, const std::string& column) {
  std::ifstream f(csv);
  std::string line;
  std::getline(f, line);
  std::vector<std::string> head;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) head.push_back(c);
  const auto col = std::find(head.begin(), head.end(), column) - head.begin();
  while (std::getline(f, line)) {
    if (line.rfind(label + ",", 0) != 0) continue;
    // The key column is quoted (it has spaces but no commas): split plainly.
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    return static_cast<std::size_t>(col) < cells.size() ? cells[col] : "";
  }
  return "";
}

}  // namespace

TEST(Converge, RerunsExactlyTheBracketingPairAtTheNextPresetAndLeavesTheSearchAlone) {
  Scratch s("pair");
  run_study(s);
  std::map<std::string, whipple::db::SeriesRecord> before;
  std::size_t own_runs = 0;
  {
    Store st = Store::open(s.db(), OpenMode::ReadOnly);
    before = series_by_name(st);
    own_runs = st.runs_of_study(st.studies()[0].id).size();
  }
  // a: 2, 4, 3, 3.5 km/s; t: 8, 24, 16 mm; f: 2, 4, 3, 3.5 km/s at fine (×1.1025: 3.5 fails).
  ASSERT_EQ(own_runs, 11u);
  ASSERT_EQ(*before["a"].bracket_safe, 3500.0);
  ASSERT_EQ(*before["a"].bracket_fail, 4000.0);
  ASSERT_EQ(*before["t"].bracket_safe, 0.016);
  ASSERT_EQ(*before["t"].bracket_fail, 0.008);

  const auto c = run_whipple(s.dir, {"converge", "--db", s.db(), "--executor", "fake", "--jobs", "2"}, {kGain});
  ASSERT_EQ(c.status, 0) << c.out << c.err;
  EXPECT_NE(c.out.find("already at the finest preset (fine): cannot be checked"), std::string::npos) << c.out;

  Store st = Store::open(s.db(), OpenMode::ReadOnly);
  auto after = series_by_name(st);
  // a (coarse): exactly its pair, 3.5 and 4 km/s, at default; not 2 or 3 km/s.
  const auto ca = st.runs_of_series(after["a"].id, RunKind::Check);
  ASSERT_EQ(ca.size(), 2u);
  for (const auto& r : ca) EXPECT_EQ(r.check_resolution, "default");
  ASSERT_TRUE(at(ca, 3500.0) && at(ca, 4000.0));
  // Each check run is its series run's command with only the preset changed.
  const auto own_a = st.runs_of_series(after["a"].id);
  EXPECT_EQ(at(ca, 3500.0)->solver_settings,
            replaced(at(own_a, 3500.0)->solver_settings, "resolution=coarse", "resolution=default"));
  EXPECT_NE(at(ca, 3500.0)->solver_settings.find("sensor.bin_width=1 mm"), std::string::npos);
  // The law at default is 1.05 × the coarse one, and the verdicts hold: 3.5 NP, 4 P.
  EXPECT_DOUBLE_EQ(*at(ca, 3500.0)->e_max, 1.05 * FakeLaw::e_max(3500, 0.010, 1.4e-3));
  EXPECT_DOUBLE_EQ(*at(ca, 4000.0)->i_max, 1.05 * FakeLaw::i_max(4000, 0.010, 1.4e-3));
  EXPECT_EQ(at(ca, 3500.0)->outcome, "NP");
  EXPECT_EQ(at(ca, 4000.0)->outcome, "P");
  // t (default): its pair 16 / 8 mm at fine, where 16 mm now fails.
  const auto ct = st.runs_of_series(after["t"].id, RunKind::Check);
  ASSERT_EQ(ct.size(), 2u);
  ASSERT_TRUE(at(ct, 0.016) && at(ct, 0.008));
  EXPECT_EQ(at(ct, 0.016)->check_resolution, "fine");
  EXPECT_EQ(at(ct, 0.016)->outcome, "P");  // 1.1025 × 0.670 = 0.739 MJ/m² > 0.71 at 16 mm
  // f (fine): no check run.
  EXPECT_TRUE(st.runs_of_series(after["f"].id, RunKind::Check).empty());

  // The check runs never enter the searches: the series rows are as before.
  for (const auto& [name, b] : before) {
    EXPECT_EQ(after[name].state, b.state) << name;
    EXPECT_EQ(after[name].threshold, b.threshold) << name;
    EXPECT_EQ(after[name].e_max_b, b.e_max_b) << name;
    EXPECT_EQ(after[name].i_max_b, b.i_max_b) << name;
  }
  // Resuming the study finds nothing to run: no new run, the same series.
  const auto again = run_whipple(s.dir, {"run", kStudy, "--db", s.db(), "--executor", "fake", "--quiet"}, {kGain});
  ASSERT_EQ(again.status, 0) << again.err;
  Store st2 = Store::open(s.db(), OpenMode::ReadOnly);
  EXPECT_EQ(st2.runs_of_study(st2.studies()[0].id).size(), own_runs);
  EXPECT_EQ(st2.runs_of_study(st2.studies()[0].id, RunKind::Check).size(), 4u);
  EXPECT_EQ(series_by_name(st2)["a"].threshold, before["a"].threshold);

  // status: a held with both metrics 5 % up (the pair's midpoint scales with the law); t changed.
  const auto status = run_whipple(s.dir, {"status", "--db", s.db()});
  EXPECT_NE(status.out.find("held at default (E_max,b +5.0%, I_max,b +5.0%)"), std::string::npos) << status.out;
  EXPECT_NE(status.out.find("CHANGED at fine"), std::string::npos) << status.out;
  // Both of t's walls fail at fine: a wall thicker than 16 mm is needed there.
  EXPECT_NE(status.out.find("check: both fail at fine: its limit there lies above 16 mm"), std::string::npos)
      << status.out;
  EXPECT_NE(status.out.find("at fine: cannot be checked"), std::string::npos) << status.out;
  EXPECT_NE(status.out.find("check runs by state: completed 4"), std::string::npos) << status.out;
  // query checks: one row per check run.
  const auto q = run_whipple(s.dir, {"query", "checks", "--db", s.db(), "--format", "csv"});
  ASSERT_EQ(q.status, 0) << q.err;
  EXPECT_EQ(std::count(q.out.begin(), q.out.end(), '\n'), 1 + 4) << q.out;
}

TEST(Converge, ReportListsEachCheckAndTheSeriesWithoutOne) {
  Scratch s("report");
  run_study(s);
  ASSERT_EQ(run_whipple(s.dir, {"converge", "--db", s.db(), "--executor", "fake", "--quiet"}, {kGain}).status, 0);
  const fs::path out = s.dir / "rep";
  const auto r = run_whipple(s.dir, {"report", "--db", s.db(), "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string md = slurp(out / "report.md");
  // S0 is series a (ordinal 0): held, both metrics +5 %.
  EXPECT_NE(md.find("held at default: Ê_max,b +5 %, Î_max,b +5 %"), std::string::npos) << md;
  EXPECT_NE(md.find("| S0 | coarse → default | 3.5 km/s: NP → NP | 4 km/s: P → P | held |"), std::string::npos) << md;
  // S1 (t): the safe verdict at 16 mm changed; no finer Ê_max,b (no safe run left).
  EXPECT_NE(md.find("| S1 | default → fine | 16 mm: NP → P | 8 mm: P → P | changed |"), std::string::npos) << md;
  EXPECT_NE(md.find("verdicts CHANGED at fine: Ê_max,b —, Î_max,b —; both fail at fine: its limit there lies above "
                    "16 mm"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("Not checked for resolution: S2."), std::string::npos) << md;
  EXPECT_NE(md.find("not checked for resolution (already at fine)"), std::string::npos) << md;
  // series.csv: S0's finer Ê_max,b is 1.05 × the coarse pair's midpoint.
  const double coarse = 0.5 * (FakeLaw::e_max(3500, 0.010, 1.4e-3) + FakeLaw::e_max(4000, 0.010, 1.4e-3));
  EXPECT_NEAR(std::stod(csv_cell(out / "series.csv", "S0", "e_max_b_check_J_per_m2")), 1.05 * coarse, 1e-3);
  EXPECT_NEAR(std::stod(csv_cell(out / "series.csv", "S0", "e_max_b_check_change")), 0.05, 1e-6);
  EXPECT_EQ(csv_cell(out / "series.csv", "S1", "check_state"), "changed");
  // The Î_max,b chart beside the Ê_max,b one: a row per series (all three converged).
  for (const char* ext : {".png", ".svg", ".gp", ".dat"}) EXPECT_TRUE(fs::exists(out / (std::string("imax_b") + ext)));
  const std::string dat = slurp(out / "imax_b.dat");
  EXPECT_EQ(std::count(dat.begin(), dat.end(), '\n') - 1, 3) << dat;
  // runs.csv: the 11 series runs and the 4 check runs.
  const std::string runs = slurp(out / "runs.csv");
  EXPECT_EQ(std::count(runs.begin(), runs.end(), '\n'), 1 + 11 + 4);
}

TEST(Converge, KilledWithSigkillResumesWithoutRerunningAFinishedCheck) {
  Scratch s("kill");
  run_study(s);
  // One check run at a time, each 0.4 s: killed right after the first ends.
  const pid_t pid = whipple::test_support::spawn_whipple(
      {"converge", "--db", s.db(), "--executor", "fake", "--jobs", "1", "--quiet"}, s.dir / "ko", s.dir / "ke",
      {kGain, "WHIPPLE_FAKE_SECONDS=0.4"});
  std::map<std::int64_t, std::string> finished;  // check run id → ended_at
  for (int i = 0; i < 3000 && finished.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    Store st = Store::open(s.db(), OpenMode::ReadOnly);
    for (const auto& r : st.runs_of_study(st.studies()[0].id, RunKind::Check))
      if (r.state == "completed") finished[r.id] = r.ended_at;
  }
  kill(pid, SIGKILL);
  ASSERT_EQ(whipple::test_support::wait_status(pid), -SIGKILL);
  ASSERT_FALSE(finished.empty()) << slurp(s.dir / "ke");
  ASSERT_LT(finished.size(), 4u);  // the resume has work left

  const auto r = run_whipple(s.dir, {"converge", "--db", s.db(), "--executor", "fake"}, {kGain});
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  Store st = Store::open(s.db(), OpenMode::ReadOnly);
  const auto checks = st.runs_of_study(st.studies()[0].id, RunKind::Check);
  // Four check runs, one row each, all completed, none failed on the way.
  ASSERT_EQ(checks.size(), 4u);
  std::set<std::pair<std::int64_t, double>> distinct;
  for (const auto& c : checks) {
    EXPECT_EQ(c.state, "completed") << c.id;
    EXPECT_EQ(c.attempts, 0) << c.id;
    distinct.insert({c.series_id, c.value});
    // A check finished before the kill was not computed again.
    if (finished.count(c.id)) {
      EXPECT_EQ(c.ended_at, finished[c.id]) << "check run " << c.id << " ran again";
    }
  }
  EXPECT_EQ(distinct.size(), 4u);
  // A third converge has nothing left to run.
  const auto third = run_whipple(s.dir, {"converge", "--db", s.db(), "--executor", "fake"}, {kGain});
  EXPECT_EQ(third.status, 0);
  EXPECT_EQ(third.out.find("run "), std::string::npos) << third.out;
}

TEST(Converge, BadInputExitsTwoAndChangesNothing) {
  Scratch s("bad");
  run_study(s);
  const std::string before = slurp(s.db());
  const auto unknown = run_whipple(s.dir, {"converge", "--db", s.db(), "--executor", "fake", "--series", "999"});
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("no series with id 999"), std::string::npos) << unknown.err;
  EXPECT_EQ(slurp(s.db()), before);
  EXPECT_EQ(run_whipple(s.dir, {"converge", "--db", s.db(), "--series", "one"}).status, 2);
  EXPECT_EQ(slurp(s.db()), before);
  // A file that is not a study store, and no file at all.
  const fs::path text = s.dir / "notes.db";
  std::ofstream(text) << "not a database\n";
  const auto bad = run_whipple(s.dir, {"converge", "--db", text.string(), "--executor", "fake"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(slurp(text), "not a database\n");
  const fs::path missing = s.dir / "missing.db";
  const auto none = run_whipple(s.dir, {"converge", "--db", missing.string(), "--executor", "fake"});
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("no database"), std::string::npos) << none.err;
  EXPECT_FALSE(fs::exists(missing));
  // --converge runs its checks locally: refused with SLURM before anything is written.
  const auto slurm = run_whipple(s.dir, {"run", kStudy, "--db", missing.string(), "--executor", "slurm", "--converge"});
  EXPECT_EQ(slurm.status, 2);
  EXPECT_FALSE(fs::exists(missing));
}

TEST(Converge, DryRunListsThePairsStillToRunAndWritesNothing) {
  Scratch s("dry");
  run_study(s);
  const std::string before = slurp(s.db());
  const auto dry = run_whipple(s.dir, {"converge", "--db", s.db(), "--dry-run", "--jobs", "2"});
  ASSERT_EQ(dry.status, 0) << dry.out << dry.err;
  // a (coarse) has its pair 3.5 / 4 km/s checked at default, t (default) its
  // 16 / 8 mm at fine; f is at fine already: four check runs in two series.
  EXPECT_NE(dry.out.find("at default, 3.5 km/s (safe) and 4 km/s (fails): 2 to run"), std::string::npos) << dry.out;
  EXPECT_NE(dry.out.find("at fine, 16 mm (safe) and 8 mm (fails): 2 to run"), std::string::npos) << dry.out;
  EXPECT_NE(dry.out.find("already at the finest preset (fine): cannot be checked"), std::string::npos) << dry.out;
  EXPECT_NE(dry.out.find("check runs: 4 to run, 0 done, in 2 series"), std::string::npos) << dry.out;
  // Priced from the store: t's three runs at default, f's four at fine.
  EXPECT_NE(dry.out.find("(mean of 3 stored runs)"), std::string::npos) << dry.out;
  EXPECT_NE(dry.out.find("(mean of 4 stored runs)"), std::string::npos) << dry.out;
  EXPECT_EQ(slurp(s.db()), before);
  {
    Store st = Store::open(s.db(), OpenMode::ReadOnly);
    EXPECT_TRUE(st.runs_of_study(st.studies()[0].id, RunKind::Check).empty());
  }
  // After the checks have run, nothing is left to run.
  ASSERT_EQ(run_whipple(s.dir, {"converge", "--db", s.db(), "--executor", "fake", "--quiet"}, {kGain}).status, 0);
  const auto after = run_whipple(s.dir, {"converge", "--db", s.db(), "--dry-run", "--series",
                                         std::to_string(1)});
  ASSERT_EQ(after.status, 0) << after.err;
  EXPECT_NE(after.out.find("held at default"), std::string::npos) << after.out;
  EXPECT_NE(after.out.find("check runs: 0 to run, 2 done, in 1 series"), std::string::npos) << after.out;
}

TEST(Converge, RunWithConvergeChecksOnceTheSeriesHaveEnded) {
  Scratch s("run");
  const auto r = run_whipple(s.dir, {"run", kStudy, "--db", s.db(), "--executor", "fake", "--converge", "--quiet"},
                             {kGain});
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  Store st = Store::open(s.db(), OpenMode::ReadOnly);
  const auto checks = st.runs_of_study(st.studies()[0].id, RunKind::Check);
  EXPECT_EQ(checks.size(), 4u);  // a's pair at default, t's at fine; f at fine has none
  EXPECT_NE(r.out.find("held at default"), std::string::npos) << r.out;
}
