// The SQLite store: schema versions and migrations, WAL, the life of a run
// (start, fail and retry, complete), one row per (series, value), check runs
// beside a series' own runs, read-only opening and the read-only guard on
// user SQL.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <string>

#include "db/store.h"

using namespace whipple::db;
namespace fs = std::filesystem;

namespace {

struct TempDb {
  fs::path dir;
  std::string path;
  TempDb() {
    dir = fs::temp_directory_path() /
          ("whipple_store_test_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
    path = (dir / "t.db").string();
  }
  ~TempDb() { fs::remove_all(dir); }
};

std::int64_t make_series(Store& s, std::int64_t* study_out = nullptr) {
  StudyRecord st;
  st.name = "s1";
  st.spec_hash = "abc";
  st.spec_path = "s1.yaml";
  st.spec_text = "study: {}";
  st.code_version = "test";
  const std::int64_t study = s.create_study(st);
  if (study_out) *study_out = study;
  SeriesRecord r;
  r.study_id = study;
  r.key = "a";
  r.kind = "threshold";
  r.wall_type = "1";
  r.wall_thickness_m = 16e-3;
  r.projectile_mass_kg_per_m = 0.011;
  r.shield_thickness_m = 1.4e-3;
  r.variable = "velocity";
  r.bracket_lo = 2000;
  r.bracket_hi = 4000;
  r.bound_lo = 2000;
  r.bound_hi = 4000;
  r.tolerance = 50;
  r.resolution = "coarse";
  r.inputs_json = "{}";
  return s.ensure_series(r);
}

std::int64_t scalar(Store& s, const std::string& sql) {
  const Table t = s.query(sql);
  return std::get<std::int64_t>(t.rows.at(0).at(0));
}

}  // namespace

TEST(Store, FreshDatabaseIsAtTheLatestSchemaVersionInWalMode) {
  TempDb t;
  Store s = Store::open(t.path, OpenMode::ReadWrite);
  EXPECT_EQ(s.schema_version(), latest_schema_version());
  EXPECT_EQ(latest_schema_version(), static_cast<int>(migrations().size()));
  // WAL is a property of the file: a second, plain connection sees it.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(t.path.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &st, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "wal");
  sqlite3_finalize(st);
  sqlite3_close(db);
  // The migrations are numbered 1..n in order.
  for (std::size_t i = 0; i < migrations().size(); ++i) EXPECT_EQ(migrations()[i].version, int(i + 1));
}

TEST(Store, OpensAnOlderSchemaAndMigratesIt) {
  TempDb t;
  {
    // A database left at version 1 by an older whipple.
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(t.path.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, migrations()[0].sql, nullptr, nullptr, nullptr), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "PRAGMA user_version = 1", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  }
  Store s = Store::open(t.path, OpenMode::ReadWrite);
  EXPECT_EQ(s.schema_version(), latest_schema_version());
  // Migration 2 made three views, migration 3 remade them and added checks_view.
  EXPECT_EQ(scalar(s, "SELECT count(*) FROM sqlite_master WHERE type = 'view'"), 4);
}

namespace {
// A database as whipple left it at schema version 2: one study, one series,
// one completed run with Ê_max (and no Î_max: version 2 had no column for it).
void write_version_2(const std::string& path) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  for (int v = 0; v < 2; ++v) ASSERT_EQ(sqlite3_exec(db, migrations()[v].sql, nullptr, nullptr, nullptr), SQLITE_OK);
  const char* rows =
      "INSERT INTO studies (id, name, spec_hash, spec_path, spec_text, created_at, code_version) "
      "VALUES (1, 'old', 'h', 'old.yaml', 'study: {}', 't', 'v');"
      "INSERT INTO series (id, study_id, key, ordinal, kind, wall_type, variable, bracket_lo, bracket_hi, "
      "bound_lo, bound_hi, tolerance, resolution, sp_is_failure, inputs_json, state, e_max_b) "
      "VALUES (1, 1, 'a', 0, 'threshold', '1', 'velocity', 2000, 4000, 2000, 4000, 50, 'coarse', 0, '{}', "
      "'converged', 715000);"
      "INSERT INTO runs (id, series_id, seq, value, state, outcome, e_max, run_dir) "
      "VALUES (7, 1, 1, 3000, 'completed', 'NP', 650000, '/r');"
      "PRAGMA user_version = 2;";
  ASSERT_EQ(sqlite3_exec(db, rows, nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
}
}  // namespace

TEST(Store, MigrationFromVersion2KeepsOldRowsWithImpulseAbsent) {
  TempDb t;
  write_version_2(t.path);
  {
    // Read-only, a version-2 file is read as it is: its runs lack Î_max.
    Store ro = Store::open(t.path, OpenMode::ReadOnly);
    EXPECT_EQ(ro.schema_version(), 2);
    const auto runs = ro.runs_of_series(1);
    ASSERT_EQ(runs.size(), 1u);
    EXPECT_FALSE(runs[0].i_max.has_value());
    EXPECT_TRUE(ro.runs_of_series(1, RunKind::Check).empty());
    EXPECT_FALSE(ro.series_of_study(1).at(0).i_max_b.has_value());
  }
  Store s = Store::open(t.path, OpenMode::ReadWrite);
  EXPECT_EQ(s.schema_version(), latest_schema_version());
  // The run keeps its id, value, outcome and Ê_max; Î_max is absent (NULL), not 0.
  const auto runs = s.runs_of_series(1);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].id, 7);
  EXPECT_DOUBLE_EQ(runs[0].value, 3000.0);
  EXPECT_EQ(runs[0].outcome, "NP");
  EXPECT_DOUBLE_EQ(*runs[0].e_max, 650000.0);
  EXPECT_FALSE(runs[0].i_max.has_value());
  EXPECT_EQ(runs[0].end_reason, "");
  EXPECT_EQ(runs[0].check_resolution, "");
  EXPECT_EQ(scalar(s, "SELECT count(*) FROM runs WHERE i_max IS NULL"), 1);
  const SeriesRecord se = s.series_of_study(1).at(0);
  EXPECT_DOUBLE_EQ(*se.e_max_b, 715000.0);
  EXPECT_FALSE(se.i_max_b.has_value());
  EXPECT_FALSE(se.i_max_overlap);
  // Version 4 gave the named velocity its unit and side.
  EXPECT_EQ(se.variable_unit, "km/s");
  EXPECT_DOUBLE_EQ(se.variable_unit_si, 1e3);
  EXPECT_EQ(se.failure_side, "above");
  // The views show the new columns, the old values in display units.
  const Table v = s.select_view("runs_view", {{"run_id", "=", std::int64_t{7}}});
  ASSERT_EQ(v.rows.size(), 1u);
  const auto col = [&](const std::string& name) {
    for (std::size_t c = 0; c < v.columns.size(); ++c)
      if (v.columns[c] == name) return v.rows[0][c];
    ADD_FAILURE() << "no column " << name;
    return Cell{};
  };
  EXPECT_DOUBLE_EQ(std::get<double>(col("e_max_MJ_m2")), 0.65);
  EXPECT_TRUE(std::holds_alternative<std::monostate>(col("i_max_kN_s_m2")));
  // The next run of the series continues its sequence.
  EXPECT_EQ(s.start_run(1, 3500.0, "/r2", "h", "", "t", "h", "c").seq, 2);
}

// A series over a scenario key keeps the unit its values are shown in, and
// limits_view shows its threshold in that unit: a strength scale as a plain
// number, a width in mm (schema version 4).
TEST(Store, AKeySeriesShowsItsThresholdInItsOwnUnit) {
  TempDb t;
  Store s = Store::open(t.path, OpenMode::ReadWrite);
  std::int64_t study = 0;
  make_series(s, &study);
  SeriesRecord r;
  r.study_id = study;
  r.key = "scale";
  r.kind = "threshold";
  r.wall_type = "1";
  r.variable = "materials.gr_ep.failure.scale";
  r.variable_unit = "";
  r.variable_unit_si = 1;
  r.failure_side = "below";
  r.bracket_lo = 0.1;
  r.bracket_hi = 0.4;
  r.bound_lo = 0.1;
  r.bound_hi = 0.4;
  r.tolerance = 0.01;
  r.resolution = "default";
  r.inputs_json = "{}";
  const std::int64_t id = s.ensure_series(r);
  SeriesRecord back;
  for (const auto& x : s.series_of_study(study))
    if (x.id == id) back = x;
  EXPECT_EQ(back.variable, r.variable);
  EXPECT_EQ(back.failure_side, "below");
  EXPECT_DOUBLE_EQ(back.variable_unit_si, 1.0);
  back.state = "converged";
  back.threshold = 0.2125;
  back.threshold_uncertainty = 0.0125;
  s.write_series_result(back);
  const Table v = s.select_view("limits_view", {{"series", "=", std::string("scale")}});
  ASSERT_EQ(v.rows.size(), 1u);
  for (std::size_t c = 0; c < v.columns.size(); ++c) {
    if (v.columns[c] == "threshold_display") {
      EXPECT_DOUBLE_EQ(std::get<double>(v.rows[0][c]), 0.2125);
    }
    if (v.columns[c] == "threshold_unit") {
      EXPECT_EQ(std::get<std::string>(v.rows[0][c]), "");
    }
  }
}

TEST(Store, CheckRunsLiveBesideTheSeriesRunsAtTheSameValue) {
  TempDb t;
  Store s = Store::open(t.path, OpenMode::ReadWrite);
  std::int64_t study = 0;
  const std::int64_t series = make_series(s, &study);
  const RunRecord own = s.start_run(series, 3000.0, "/a", "h", "", "t", "abc", "c");
  const RunRecord check = s.start_run(series, 3000.0, "/a-default", "h", "", "t", "abc", "c", "default");
  // Same value, its own row and sequence number.
  EXPECT_NE(check.id, own.id);
  EXPECT_EQ(check.seq, 2);
  EXPECT_EQ(check.check_resolution, "default");
  // Asked again: the same check row.
  EXPECT_EQ(s.start_run(series, 3000.0, "/x", "h", "", "t", "abc", "c", "default").id, check.id);
  RunEnd ok;
  ok.completed = true;
  ok.outcome = "P";
  ok.e_max = 0.8e6;
  ok.i_max = 520.0;
  ok.i_max_x = 0.002;
  ok.end_reason = "perforated";
  ok.wall_seconds = 40.0;
  s.finish_run(check.id, ok, 3);
  // The series' own runs never include the check run, and the reverse.
  ASSERT_EQ(s.runs_of_series(series).size(), 1u);
  EXPECT_EQ(s.runs_of_series(series)[0].id, own.id);
  const auto checks = s.runs_of_series(series, RunKind::Check);
  ASSERT_EQ(checks.size(), 1u);
  EXPECT_DOUBLE_EQ(*checks[0].i_max, 520.0);
  EXPECT_DOUBLE_EQ(*checks[0].i_max_x, 0.002);
  EXPECT_EQ(checks[0].end_reason, "perforated");
  EXPECT_EQ(s.runs_of_study(study).size(), 1u);
  EXPECT_EQ(s.runs_of_study(study, RunKind::Check).size(), 1u);
  EXPECT_EQ(s.running_runs(study).size(), 1u);  // the own run, still running
  EXPECT_TRUE(s.running_runs(study, RunKind::Check).empty());
  // checks_view pairs it with the series' run at the same value.
  const Table v = s.select_view("checks_view", {});
  ASSERT_EQ(v.rows.size(), 1u);
  EXPECT_EQ(s.select_view("runs_view", {}).rows.size(), 1u);
  // In the cost estimate a check run counts at its own preset, the series'
  // run at the series' (coarse).
  ok.wall_seconds = 10.0;
  s.finish_run(own.id, ok, 3);
  const auto by = s.wall_seconds_by_resolution();
  ASSERT_EQ(by.size(), 2u);
  EXPECT_EQ(std::get<0>(by[0]), "coarse");
  EXPECT_DOUBLE_EQ(std::get<1>(by[0]), 10.0);
  EXPECT_EQ(std::get<0>(by[1]), "default");
  EXPECT_DOUBLE_EQ(std::get<1>(by[1]), 40.0);
  // A paper-kind series with a wall says nothing of what a `whipple:` shot
  // or a debris-only run costs.
  EXPECT_TRUE(s.wall_seconds_by_resolution(Store::CostClass::Whipple).empty());
  EXPECT_TRUE(s.wall_seconds_by_resolution(Store::CostClass::DebrisOnly).empty());
  // A debris-only series (`wall_type: none`) is costed on its own: its run
  // moves neither the wall runs' mean nor the whipple kind's.
  SeriesRecord debris;
  debris.study_id = study;
  debris.key = "debris";
  debris.kind = "sweep";
  debris.wall_type = "none";
  debris.variable = "velocity";
  debris.resolution = "coarse";
  debris.inputs_json = "{}";
  const std::int64_t d = s.ensure_series(debris);
  const RunRecord shot = s.start_run(d, 4000.0, "/d", "h", "", "t", "abc", "c");
  ok.wall_seconds = 17.0;
  s.finish_run(shot.id, ok, 3);
  const auto only = s.wall_seconds_by_resolution(Store::CostClass::DebrisOnly);
  ASSERT_EQ(only.size(), 1u);
  EXPECT_EQ(std::get<0>(only[0]), "coarse");
  EXPECT_DOUBLE_EQ(std::get<1>(only[0]), 17.0);
  EXPECT_EQ(std::get<2>(only[0]), 1);
  EXPECT_DOUBLE_EQ(std::get<1>(s.wall_seconds_by_resolution()[0]), 10.0);
  EXPECT_TRUE(s.wall_seconds_by_resolution(Store::CostClass::Whipple).empty());
}

TEST(Store, RefusesANewerSchema) {
  TempDb t;
  {
    Store s = Store::open(t.path, OpenMode::ReadWrite);
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(t.path.c_str(), &db), SQLITE_OK);
  sqlite3_exec(db, "PRAGMA user_version = 99", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  EXPECT_THROW(Store::open(t.path, OpenMode::ReadWrite), Error);
  EXPECT_THROW(Store::open(t.path, OpenMode::ReadOnly), Error);
}

TEST(Store, ReadOnlyNeverCreatesAFile) {
  TempDb t;
  EXPECT_THROW(Store::open(t.path, OpenMode::ReadOnly), Error);
  EXPECT_FALSE(fs::exists(t.path));
}

TEST(Store, RunLifecycleWithRetriesAndOneRowPerValue) {
  TempDb t;
  Store s = Store::open(t.path, OpenMode::ReadWrite);
  const std::int64_t series = make_series(s);
  // Same key: the same series.
  std::int64_t study = 0;
  EXPECT_EQ(s.series_of_study(1).size(), 1u);
  (void)study;

  RunRecord r = s.start_run(series, 3000.0, "/tmp/x", "host", "pid:1", "t0", "abc", "cmd");
  EXPECT_EQ(r.state, "running");
  EXPECT_EQ(r.seq, 1);
  // Asked again (a resumed search): the same row, not a second one.
  RunRecord again = s.start_run(series, 3000.0, "/tmp/y", "host", "pid:2", "t1", "abc", "cmd");
  EXPECT_EQ(again.id, r.id);
  EXPECT_EQ(scalar(s, "SELECT count(*) FROM runs"), 1);

  // Two failures with max_attempts 3: back to pending each time; the third is final.
  RunEnd fail;
  fail.completed = false;
  fail.message = "non-finite density";
  s.finish_run(r.id, fail, 3);
  EXPECT_EQ(s.runs_of_series(series).at(0).state, "pending");
  s.start_run(series, 3000.0, "/tmp/x", "host", "", "t2", "abc", "cmd");
  s.finish_run(r.id, fail, 3);
  EXPECT_EQ(s.runs_of_series(series).at(0).attempts, 2);
  s.start_run(series, 3000.0, "/tmp/x", "host", "", "t3", "abc", "cmd");
  s.finish_run(r.id, fail, 3);
  RunRecord f = s.runs_of_series(series).at(0);
  EXPECT_EQ(f.state, "failed");
  EXPECT_EQ(f.attempts, 3);
  EXPECT_EQ(f.message, "non-finite density");
  // A failed run is not restarted by start_run.
  EXPECT_EQ(s.start_run(series, 3000.0, "/tmp/x", "h", "", "t4", "abc", "c").state, "failed");

  RunRecord r2 = s.start_run(series, 4000.0, "/tmp/z", "host", "", "t0", "abc", "cmd");
  EXPECT_EQ(r2.seq, 2);
  RunEnd ok;
  ok.completed = true;
  ok.outcome = "P";
  ok.e_max = 0.8e6;
  ok.wall_seconds = 12.5;
  ok.result_path = "/tmp/z/result.json";
  ok.executor_handle = "pid:7";
  s.finish_run(r2.id, ok, 3);
  RunRecord c = s.runs_of_series(series).at(1);
  EXPECT_EQ(c.state, "completed");
  EXPECT_EQ(c.outcome, "P");
  EXPECT_DOUBLE_EQ(*c.e_max, 0.8e6);
  EXPECT_EQ(c.executor_handle, "pid:7");
  EXPECT_EQ(c.spec_hash, "abc");
  EXPECT_EQ(c.host, "host");
}

TEST(Store, RequeueMovesOnlyRunningRuns) {
  TempDb t;
  Store s = Store::open(t.path, OpenMode::ReadWrite);
  std::int64_t study = 0;
  const std::int64_t series = make_series(s, &study);
  RunRecord a = s.start_run(series, 2000.0, "/a", "h", "", "t", "abc", "c");
  RunRecord b = s.start_run(series, 4000.0, "/b", "h", "", "t", "abc", "c");
  RunEnd ok;
  ok.completed = true;
  ok.outcome = "NP";
  s.finish_run(a.id, ok, 3);
  ASSERT_EQ(s.running_runs(study).size(), 1u);
  s.requeue_run(a.id);  // completed: untouched
  s.requeue_run(b.id);
  EXPECT_EQ(s.runs_of_series(series).at(0).state, "completed");
  EXPECT_EQ(s.runs_of_series(series).at(1).state, "pending");
  EXPECT_TRUE(s.running_runs(study).empty());
}

TEST(Store, NestedTransactionsCommitOnce) {
  TempDb t;
  Store s = Store::open(t.path, OpenMode::ReadWrite);
  const std::int64_t series = make_series(s);
  {
    Transaction outer(s);
    s.start_run(series, 2000.0, "/a", "h", "", "t", "abc", "c");
    s.start_run(series, 4000.0, "/b", "h", "", "t", "abc", "c");
    // Not committed: rolled back with the outer transaction.
  }
  EXPECT_EQ(scalar(s, "SELECT count(*) FROM runs"), 0);
  {
    Transaction outer(s);
    s.start_run(series, 2000.0, "/a", "h", "", "t", "abc", "c");
    outer.commit();
  }
  EXPECT_EQ(scalar(s, "SELECT count(*) FROM runs"), 1);
}

TEST(Store, UserSqlMustBeReadOnly) {
  TempDb t;
  Store s = Store::open(t.path, OpenMode::ReadWrite);
  make_series(s);
  EXPECT_THROW(s.query("DELETE FROM runs"), Error);
  EXPECT_THROW(s.query("UPDATE series SET state = 'x'"), Error);
  EXPECT_THROW(s.query("SELECT 1; DELETE FROM runs"), Error);
  EXPECT_EQ(scalar(s, "SELECT count(*) FROM series"), 1);
  // A read-only connection cannot write even through the Store API.
  Store ro = Store::open(t.path, OpenMode::ReadOnly);
  EXPECT_THROW(ro.start_run(1, 1.0, "/x", "h", "", "t", "abc", "c"), Error);
  EXPECT_EQ(scalar(ro, "SELECT count(*) FROM runs"), 0);
}

TEST(Store, SelectViewBindsValuesAndChecksColumns) {
  TempDb t;
  Store s = Store::open(t.path, OpenMode::ReadWrite);
  make_series(s);
  const Table one = s.select_view("series_view", {{"wall_type", "=", std::string("1")}});
  EXPECT_EQ(one.rows.size(), 1u);
  const Table none = s.select_view("series_view", {{"wall_type", "=", std::string("1' OR '1'='1")}});
  EXPECT_EQ(none.rows.size(), 0u);  // bound as a value, not SQL
  const Table wall = s.select_view("series_view", {{"wall_mm", ">", 15.0}, {"wall_mm", "<", 17.0}});
  EXPECT_EQ(wall.rows.size(), 1u);  // 16 mm in display units
  EXPECT_THROW(s.select_view("series_view", {{"no_such", "=", std::int64_t{1}}}), Error);
  EXPECT_THROW(s.select_view("runs; DROP TABLE runs", {}), Error);
}
