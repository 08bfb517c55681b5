#include "db/store.h"

#include <sqlite3.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include <unistd.h>

namespace whipple::db {

namespace {

// Long enough to outlast any write transaction of the orchestrator (each
// commits one run's row), short enough that a wedged writer is reported.
constexpr int kBusyTimeoutMs = 30000;

[[noreturn]] void fail(sqlite3* db, const std::string& what) {
  throw Error(what + ": " + (db ? sqlite3_errmsg(db) : "out of memory"));
}

// A prepared statement: bind by position (1-based), step, read columns.
class Stmt {
 public:
  Stmt(sqlite3* db, const std::string& sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st_, nullptr) != SQLITE_OK)
      fail(db, "cannot prepare \"" + sql.substr(0, 80) + "\"");
  }
  ~Stmt() { sqlite3_finalize(st_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  Stmt& bind(int i, std::int64_t v) { check(sqlite3_bind_int64(st_, i, v)); return *this; }
  Stmt& bind(int i, int v) { return bind(i, static_cast<std::int64_t>(v)); }
  Stmt& bind(int i, bool v) { return bind(i, static_cast<std::int64_t>(v ? 1 : 0)); }
  Stmt& bind(int i, double v) { check(sqlite3_bind_double(st_, i, v)); return *this; }
  Stmt& bind(int i, const std::string& v) {
    check(sqlite3_bind_text(st_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Stmt& bind(int i, const char* v) { return bind(i, std::string(v)); }
  Stmt& bind(int i, const std::optional<double>& v) {
    if (v) return bind(i, *v);
    check(sqlite3_bind_null(st_, i));
    return *this;
  }
  Stmt& bind(int i, const std::optional<int>& v) {
    if (v) return bind(i, *v);
    check(sqlite3_bind_null(st_, i));
    return *this;
  }
  Stmt& bind(int i, const Cell& c) {
    if (std::holds_alternative<std::int64_t>(c)) return bind(i, std::get<std::int64_t>(c));
    if (std::holds_alternative<double>(c)) return bind(i, std::get<double>(c));
    if (std::holds_alternative<std::string>(c)) return bind(i, std::get<std::string>(c));
    check(sqlite3_bind_null(st_, i));
    return *this;
  }

  // true: a row is ready; false: done.
  bool step() {
    const int rc = sqlite3_step(st_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail(db_, "statement failed");
  }
  void run() {
    while (step()) {
    }
  }

  std::int64_t i64(int c) const { return sqlite3_column_int64(st_, c); }
  int i32(int c) const { return sqlite3_column_int(st_, c); }
  double real(int c) const { return sqlite3_column_double(st_, c); }
  std::string text(int c) const {
    const auto* p = sqlite3_column_text(st_, c);
    return p ? std::string(reinterpret_cast<const char*>(p),
                           static_cast<std::size_t>(sqlite3_column_bytes(st_, c)))
             : std::string();
  }
  std::optional<double> opt_real(int c) const {
    if (sqlite3_column_type(st_, c) == SQLITE_NULL) return std::nullopt;
    return real(c);
  }
  std::optional<int> opt_int(int c) const {
    if (sqlite3_column_type(st_, c) == SQLITE_NULL) return std::nullopt;
    return i32(c);
  }
  std::optional<std::int64_t> opt_i64(int c) const {
    if (sqlite3_column_type(st_, c) == SQLITE_NULL) return std::nullopt;
    return i64(c);
  }
  sqlite3_stmt* raw() { return st_; }

 private:
  void check(int rc) {
    if (rc != SQLITE_OK) fail(db_, "cannot bind a parameter");
  }
  sqlite3* db_;
  sqlite3_stmt* st_ = nullptr;
};

const char* kSeriesColumns =
    "id, study_id, key, ordinal, kind, wall_type, wall_thickness_m, projectile_mass_kg_per_m, "
    "shield_thickness_m, velocity_m_per_s, variable, bracket_lo, bracket_hi, bound_lo, bound_hi, "
    "tolerance, sweep_values, resolution, sp_is_failure, inputs_json, state, bracket_safe, "
    "bracket_fail, threshold, threshold_uncertainty, e_max_b, e_max_b_uncertainty, "
    "e_max_overlap, message";
// Columns of schema version 3, and what stands for them in an older file.
const char* kSeriesColumnsV3 = ", i_max_b, i_max_b_uncertainty, i_max_overlap";
const char* kSeriesColumnsBeforeV3 = ", NULL, NULL, 0";
// Version 4; before it the variables were the four named ones, whose units
// the migration's table gives (the same as study/input/study_spec's).
const char* kSeriesColumnsV4 = ", variable_unit, variable_unit_si, failure_side";
const char* kSeriesColumnsBeforeV4 =
    ", CASE variable WHEN 'velocity' THEN 'km/s' WHEN 'projectile_mass' THEN 'g/cm' ELSE 'mm' END"
    ", CASE variable WHEN 'velocity' THEN 1e3 WHEN 'projectile_mass' THEN 0.1 ELSE 1e-3 END"
    ", CASE variable WHEN 'velocity' THEN 'above' WHEN 'projectile_mass' THEN 'above' ELSE 'below' END";

SeriesRecord read_series(const Stmt& q) {
  SeriesRecord s;
  int c = 0;
  s.id = q.i64(c++);
  s.study_id = q.i64(c++);
  s.key = q.text(c++);
  s.ordinal = q.i32(c++);
  s.kind = q.text(c++);
  s.wall_type = q.text(c++);
  s.wall_thickness_m = q.opt_real(c++);
  s.projectile_mass_kg_per_m = q.opt_real(c++);
  s.shield_thickness_m = q.opt_real(c++);
  s.velocity_m_per_s = q.opt_real(c++);
  s.variable = q.text(c++);
  s.bracket_lo = q.real(c++);
  s.bracket_hi = q.real(c++);
  s.bound_lo = q.real(c++);
  s.bound_hi = q.real(c++);
  s.tolerance = q.real(c++);
  s.sweep_values = q.text(c++);
  s.resolution = q.text(c++);
  s.sp_is_failure = q.i32(c++) != 0;
  s.inputs_json = q.text(c++);
  s.state = q.text(c++);
  s.bracket_safe = q.opt_real(c++);
  s.bracket_fail = q.opt_real(c++);
  s.threshold = q.opt_real(c++);
  s.threshold_uncertainty = q.opt_real(c++);
  s.e_max_b = q.opt_real(c++);
  s.e_max_b_uncertainty = q.opt_real(c++);
  s.e_max_overlap = q.i32(c++) != 0;
  s.message = q.text(c++);
  s.i_max_b = q.opt_real(c++);
  s.i_max_b_uncertainty = q.opt_real(c++);
  s.i_max_overlap = q.i32(c++) != 0;
  s.variable_unit = q.text(c++);
  s.variable_unit_si = q.real(c++);
  s.failure_side = q.text(c++);
  return s;
}

const char* kRunColumns =
    "id, series_id, seq, value, state, attempts, outcome, e_max, e_max_x, message, run_dir, "
    "result_path, code_version, spec_hash, host, executor_handle, started_at, ended_at, "
    "wall_seconds, solver_settings, exit_code";
const char* kRunColumnsV3 = ", i_max, i_max_x, end_reason, check_resolution";
const char* kRunColumnsBeforeV3 = ", NULL, NULL, '', ''";
const char* kRunColumnsV5 = ", fingerprint, reused_from";
const char* kRunColumnsBeforeV5 = ", '', NULL";

RunRecord read_run(const Stmt& q) {
  RunRecord r;
  int c = 0;
  r.id = q.i64(c++);
  r.series_id = q.i64(c++);
  r.seq = q.i32(c++);
  r.value = q.real(c++);
  r.state = q.text(c++);
  r.attempts = q.i32(c++);
  r.outcome = q.text(c++);
  r.e_max = q.opt_real(c++);
  r.e_max_x = q.opt_real(c++);
  r.message = q.text(c++);
  r.run_dir = q.text(c++);
  r.result_path = q.text(c++);
  r.code_version = q.text(c++);
  r.spec_hash = q.text(c++);
  r.host = q.text(c++);
  r.executor_handle = q.text(c++);
  r.started_at = q.text(c++);
  r.ended_at = q.text(c++);
  r.wall_seconds = q.opt_real(c++);
  r.solver_settings = q.text(c++);
  r.exit_code = q.opt_int(c++);
  r.i_max = q.opt_real(c++);
  r.i_max_x = q.opt_real(c++);
  r.end_reason = q.text(c++);
  r.check_resolution = q.text(c++);
  r.fingerprint = q.text(c++);
  r.reused_from = q.opt_i64(c++);
  return r;
}

// Every row of a query over run_columns(), in its order.
std::vector<RunRecord> read_runs(Stmt& q) {
  std::vector<RunRecord> out;
  while (q.step()) out.push_back(read_run(q));
  return out;
}

StudyRecord read_study(const Stmt& q) {
  StudyRecord s;
  s.id = q.i64(0);
  s.name = q.text(1);
  s.spec_hash = q.text(2);
  s.spec_path = q.text(3);
  s.spec_text = q.text(4);
  s.created_at = q.text(5);
  s.code_version = q.text(6);
  s.archived = q.i32(7) != 0;
  return s;
}
const char* kStudyColumns =
    "id, name, spec_hash, spec_path, spec_text, created_at, code_version, archived";

}  // namespace

std::string utc_now_iso8601() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  return buf;
}

namespace {
// A new database is made under a temporary name and renamed into place once
// its schema is complete, so a reader never meets a file without tables.
void create_atomically(const std::string& path) {
  namespace fs = std::filesystem;
  if (fs::exists(path)) return;
  const std::string tmp = path + ".creating-" + std::to_string(::getpid());
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(tmp.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw Error("cannot create database " + path + ": " + msg);
  }
  char* err = nullptr;
  std::string sql = "PRAGMA journal_mode = WAL; BEGIN;";
  for (const Migration& m : migrations())
    sql += std::string(m.sql) + "; PRAGMA user_version = " + std::to_string(m.version) + ";";
  sql += "COMMIT; PRAGMA wal_checkpoint(TRUNCATE);";
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
  const std::string msg = err ? err : "";
  sqlite3_free(err);
  sqlite3_close(db);  // checkpoints and removes -wal / -shm
  std::error_code ec;
  if (rc != SQLITE_OK) {
    fs::remove(tmp, ec);
    throw Error("cannot create database " + path + ": " + msg);
  }
  // link() fails if another process created the file meanwhile: theirs wins.
  if (::link(tmp.c_str(), path.c_str()) != 0 && !fs::exists(path)) {
    fs::remove(tmp, ec);
    throw Error("cannot create database " + path);
  }
  fs::remove(tmp, ec);
}
}  // namespace

Store Store::open(const std::string& path, OpenMode mode) {
  if (mode == OpenMode::ReadWrite) create_atomically(path);
  Store s;
  s.path_ = path;
  s.read_only_ = mode == OpenMode::ReadOnly;
  if (s.read_only_ && !std::filesystem::exists(path))
    throw Error("no database at " + path);
  const int flags = s.read_only_ ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  if (sqlite3_open_v2(path.c_str(), &s.db_, flags | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
    const std::string msg = s.db_ ? sqlite3_errmsg(s.db_) : "out of memory";
    throw Error("cannot open database " + path + ": " + msg);
  }
  sqlite3_busy_timeout(s.db_, kBusyTimeoutMs);
  sqlite3_extended_result_codes(s.db_, 1);
  if (!s.read_only_) {
    s.exec("PRAGMA journal_mode = WAL");
    // FULL: a committed run survives a power cut, not only a crash.
    s.exec("PRAGMA synchronous = FULL");
    s.exec("PRAGMA foreign_keys = ON");
    s.migrate();
  } else {
    const int v = s.schema_version();
    if (v == 0) throw Error(path + " is not a whipple database (schema version 0)");
    if (v > latest_schema_version())
      throw Error(path + " has schema version " + std::to_string(v) +
                  ", newer than this whipple knows (" + std::to_string(latest_schema_version()) +
                  ")");
  }
  s.schema_ = s.schema_version();
  return s;
}

Store::Store(Store&& o) noexcept
    : db_(o.db_), path_(std::move(o.path_)), read_only_(o.read_only_), schema_(o.schema_) {
  o.db_ = nullptr;
}
Store& Store::operator=(Store&& o) noexcept {
  if (this != &o) {
    if (db_) sqlite3_close(db_);
    db_ = o.db_;
    o.db_ = nullptr;
    path_ = std::move(o.path_);
    read_only_ = o.read_only_;
    schema_ = o.schema_;
  }
  return *this;
}
Store::~Store() {
  if (db_) sqlite3_close(db_);
}

void Store::exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    throw Error(std::string("SQL failed: ") + msg);
  }
}

std::string Store::series_columns() const {
  return std::string(kSeriesColumns) + (schema_ >= 3 ? kSeriesColumnsV3 : kSeriesColumnsBeforeV3) +
         (schema_ >= 4 ? kSeriesColumnsV4 : kSeriesColumnsBeforeV4);
}
std::string Store::run_columns() const {
  return std::string(kRunColumns) + (schema_ >= 3 ? kRunColumnsV3 : kRunColumnsBeforeV3) +
         (schema_ >= 5 ? kRunColumnsV5 : kRunColumnsBeforeV5);
}
std::string Store::run_kind_filter(RunKind kind) const {
  if (schema_ < 3) return kind == RunKind::Search ? "1" : "0";  // no check runs before version 3
  return kind == RunKind::Search ? "check_resolution = ''" : "check_resolution != ''";
}

int Store::schema_version() {
  Stmt q(db_, "PRAGMA user_version");
  q.step();
  return q.i32(0);
}

void Store::migrate() {
  // The version check and the steps run under one write lock, so two
  // processes opening a fresh file do not both apply migration 1.
  Transaction t(*this);
  const int current = schema_version();
  if (current > latest_schema_version())
    throw Error(path_ + " has schema version " + std::to_string(current) +
                ", newer than this whipple knows (" + std::to_string(latest_schema_version()) + ")");
  for (const Migration& m : migrations()) {
    if (m.version <= current) continue;
    exec(m.sql);
    exec(("PRAGMA user_version = " + std::to_string(m.version)).c_str());
  }
  t.commit();
}

Transaction::Transaction(Store& s) : s_(s) {
  if (s.read_only_) throw Error("write to a database opened read-only");
  // Inside an open transaction this one is part of it (the outer one
  // commits): a caller can group several writes into one commit.
  if (!sqlite3_get_autocommit(s_.db_)) {
    done_ = true;
    return;
  }
  s_.exec("BEGIN IMMEDIATE");
}
Transaction::~Transaction() {
  if (!done_) sqlite3_exec(s_.db_, "ROLLBACK", nullptr, nullptr, nullptr);
}
void Transaction::commit() {
  if (done_) return;
  s_.exec("COMMIT");
  done_ = true;
}

// --- studies ---------------------------------------------------------------

std::optional<StudyRecord> Store::find_study(const std::string& name) {
  Stmt q(db_, std::string("SELECT ") + kStudyColumns +
                  " FROM studies WHERE name = ?1 AND archived = 0");
  q.bind(1, name);
  if (!q.step()) return std::nullopt;
  return read_study(q);
}

std::vector<StudyRecord> Store::studies() {
  Stmt q(db_, std::string("SELECT ") + kStudyColumns + " FROM studies WHERE archived = 0 ORDER BY id");
  std::vector<StudyRecord> out;
  while (q.step()) out.push_back(read_study(q));
  return out;
}

std::int64_t Store::create_study(const StudyRecord& s) {
  Transaction t(*this);
  Stmt q(db_,
         "INSERT INTO studies (name, spec_hash, spec_path, spec_text, created_at, code_version) "
         "VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  q.bind(1, s.name).bind(2, s.spec_hash).bind(3, s.spec_path).bind(4, s.spec_text)
      .bind(5, s.created_at.empty() ? utc_now_iso8601() : s.created_at).bind(6, s.code_version);
  q.run();
  const std::int64_t id = sqlite3_last_insert_rowid(db_);
  t.commit();
  return id;
}

void Store::update_study_text(std::int64_t id, const std::string& spec_path, const std::string& spec_text) {
  Stmt q(db_, "UPDATE studies SET spec_path = ?1, spec_text = ?2 WHERE id = ?3");
  q.bind(1, spec_path).bind(2, spec_text).bind(3, id);
  q.run();
}

void Store::archive_study(std::int64_t id) {
  Transaction t(*this);
  Stmt q(db_, "UPDATE studies SET archived = 1 WHERE id = ?1");
  q.bind(1, id).run();
  t.commit();
}

// --- series ----------------------------------------------------------------

std::int64_t Store::ensure_series(const SeriesRecord& s) {
  Transaction t(*this);
  {
    Stmt q(db_, "SELECT id FROM series WHERE study_id = ?1 AND key = ?2");
    q.bind(1, s.study_id).bind(2, s.key);
    if (q.step()) {
      const std::int64_t id = q.i64(0);
      t.commit();
      return id;
    }
  }
  Stmt q(db_,
         "INSERT INTO series (study_id, key, ordinal, kind, wall_type, wall_thickness_m, "
         "projectile_mass_kg_per_m, shield_thickness_m, velocity_m_per_s, variable, bracket_lo, "
         "bracket_hi, bound_lo, bound_hi, tolerance, sweep_values, resolution, sp_is_failure, "
         "inputs_json, state, variable_unit, variable_unit_si, failure_side) VALUES (?1, ?2, ?3, ?4, "
         "?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, 'pending', ?20, ?21, ?22)");
  q.bind(1, s.study_id).bind(2, s.key).bind(3, s.ordinal).bind(4, s.kind).bind(5, s.wall_type)
      .bind(6, s.wall_thickness_m).bind(7, s.projectile_mass_kg_per_m).bind(8, s.shield_thickness_m)
      .bind(9, s.velocity_m_per_s).bind(10, s.variable).bind(11, s.bracket_lo)
      .bind(12, s.bracket_hi).bind(13, s.bound_lo).bind(14, s.bound_hi).bind(15, s.tolerance)
      .bind(16, s.sweep_values.empty() ? std::string("[]") : s.sweep_values)
      .bind(17, s.resolution).bind(18, s.sp_is_failure).bind(19, s.inputs_json)
      .bind(20, s.variable_unit).bind(21, s.variable_unit_si).bind(22, s.failure_side);
  q.run();
  const std::int64_t id = sqlite3_last_insert_rowid(db_);
  t.commit();
  return id;
}

std::vector<SeriesRecord> Store::series_of_study(std::int64_t study_id) {
  Stmt q(db_, "SELECT " + series_columns() + " FROM series WHERE study_id = ?1 ORDER BY ordinal, id");
  q.bind(1, study_id);
  std::vector<SeriesRecord> out;
  while (q.step()) out.push_back(read_series(q));
  return out;
}

void Store::write_series_result(const SeriesRecord& s) {
  Transaction t(*this);
  Stmt q(db_,
         "UPDATE series SET state = ?2, bracket_safe = ?3, bracket_fail = ?4, threshold = ?5, "
         "threshold_uncertainty = ?6, e_max_b = ?7, e_max_b_uncertainty = ?8, "
         "e_max_overlap = ?9, message = ?10, i_max_b = ?11, i_max_b_uncertainty = ?12, "
         "i_max_overlap = ?13 WHERE id = ?1");
  q.bind(1, s.id).bind(2, s.state).bind(3, s.bracket_safe).bind(4, s.bracket_fail)
      .bind(5, s.threshold).bind(6, s.threshold_uncertainty).bind(7, s.e_max_b)
      .bind(8, s.e_max_b_uncertainty).bind(9, s.e_max_overlap).bind(10, s.message)
      .bind(11, s.i_max_b).bind(12, s.i_max_b_uncertainty).bind(13, s.i_max_overlap);
  q.run();
  t.commit();
}

// --- runs ------------------------------------------------------------------

RunRecord Store::start_run(std::int64_t series_id, double value, const std::string& run_dir,
                           const std::string& host, const std::string& handle,
                           const std::string& started_at, const std::string& spec_hash,
                           const std::string& solver_settings, const std::string& check_resolution) {
  Transaction t(*this);
  {
    Stmt q(db_,
           "INSERT INTO runs (series_id, seq, value, run_dir, check_resolution) SELECT ?1, "
           "coalesce(max(seq), 0) + 1, ?2, ?3, ?4 FROM runs WHERE series_id = ?1 "
           "ON CONFLICT (series_id, check_resolution, value) DO NOTHING");
    q.bind(1, series_id).bind(2, value).bind(3, run_dir).bind(4, check_resolution);
    q.run();
  }
  {
    Stmt q(db_,
           "UPDATE runs SET state = 'running', host = ?3, executor_handle = ?4, started_at = ?5, "
           "spec_hash = ?6, solver_settings = ?7, ended_at = '' WHERE series_id = ?1 AND value = ?2 "
           "AND check_resolution = ?8 AND state IN ('pending', 'cancelled')");
    q.bind(1, series_id).bind(2, value).bind(3, host).bind(4, handle).bind(5, started_at)
        .bind(6, spec_hash).bind(7, solver_settings).bind(8, check_resolution);
    q.run();
  }
  Stmt q(db_, "SELECT " + run_columns() +
                  " FROM runs WHERE series_id = ?1 AND value = ?2 AND check_resolution = ?3");
  q.bind(1, series_id).bind(2, value).bind(3, check_resolution);
  if (!q.step()) throw Error("run vanished after insert");
  RunRecord r = read_run(q);
  t.commit();
  return r;
}

std::vector<RunRecord> Store::runs_of_series(std::int64_t series_id, RunKind kind) {
  Stmt q(db_, "SELECT " + run_columns() + " FROM runs WHERE series_id = ?1 AND " + run_kind_filter(kind) +
                  " ORDER BY seq");
  q.bind(1, series_id);
  return read_runs(q);
}

std::vector<RunRecord> Store::study_runs_where(std::int64_t study_id, RunKind kind, const std::string& condition) {
  Stmt q(db_, "SELECT " + run_columns() + " FROM runs WHERE " + condition + run_kind_filter(kind) +
                  " AND series_id IN (SELECT id FROM series WHERE study_id = ?1) ORDER BY series_id, seq");
  q.bind(1, study_id);
  return read_runs(q);
}

std::vector<RunRecord> Store::runs_of_study(std::int64_t study_id, RunKind kind) {
  return study_runs_where(study_id, kind, "");
}

std::vector<RunRecord> Store::running_runs(std::int64_t study_id, RunKind kind) {
  return study_runs_where(study_id, kind, "state = 'running' AND ");
}

void Store::set_handle(std::int64_t run_id, const std::string& handle) {
  Transaction t(*this);
  Stmt q(db_, "UPDATE runs SET executor_handle = ?2 WHERE id = ?1");
  q.bind(1, run_id).bind(2, handle).run();
  t.commit();
}

void Store::finish_run(std::int64_t run_id, const RunEnd& e, int max_attempts) {
  Transaction t(*this);
  if (e.completed) {
    Stmt q(db_,
           "UPDATE runs SET state = 'completed', outcome = ?2, e_max = ?3, e_max_x = ?4, "
           "message = ?5, result_path = ?6, code_version = ?7, ended_at = ?8, wall_seconds = ?9, "
           "exit_code = ?10, executor_handle = CASE WHEN ?11 = '' THEN executor_handle ELSE ?11 END, "
           "i_max = ?12, i_max_x = ?13, end_reason = ?14, "
           "fingerprint = CASE WHEN ?15 = '' THEN fingerprint ELSE ?15 END WHERE id = ?1");
    q.bind(1, run_id).bind(2, e.outcome).bind(3, e.e_max).bind(4, e.e_max_x).bind(5, e.message)
        .bind(6, e.result_path).bind(7, e.code_version).bind(8, e.ended_at).bind(9, e.wall_seconds)
        .bind(10, e.exit_code).bind(11, e.executor_handle).bind(12, e.i_max).bind(13, e.i_max_x)
        .bind(14, e.end_reason).bind(15, e.fingerprint);
    q.run();
  } else {
    // attempts counts failures; below the limit the run goes back to the queue.
    Stmt q(db_,
           "UPDATE runs SET attempts = attempts + 1, "
           "state = CASE WHEN attempts + 1 < ?2 THEN 'pending' ELSE 'failed' END, "
           "message = ?3, result_path = ?4, code_version = ?5, ended_at = ?6, wall_seconds = ?7, "
           "exit_code = ?8, executor_handle = CASE WHEN ?9 = '' THEN executor_handle ELSE ?9 END, "
           "end_reason = ?10 WHERE id = ?1");
    q.bind(1, run_id).bind(2, max_attempts).bind(3, e.message).bind(4, e.result_path)
        .bind(5, e.code_version).bind(6, e.ended_at).bind(7, e.wall_seconds).bind(8, e.exit_code)
        .bind(9, e.executor_handle).bind(10, e.end_reason);
    q.run();
  }
  t.commit();
}

void Store::set_fingerprint(std::int64_t run_id, const std::string& fingerprint) {
  Transaction t(*this);
  Stmt q(db_, "UPDATE runs SET fingerprint = ?2 WHERE id = ?1");
  q.bind(1, run_id).bind(2, fingerprint).run();
  t.commit();
}

std::vector<RunRecord> Store::completed_runs_with_fingerprint(const std::string& fingerprint,
                                                              const std::string& code_version) {
  if (fingerprint.empty()) return {};
  // Runs computed first before runs that were themselves reused, oldest first.
  Stmt q(db_, "SELECT " + run_columns() +
                  " FROM runs WHERE fingerprint = ?1 AND state = 'completed' AND (?2 = '' OR code_version = ?2) "
                  "ORDER BY reused_from IS NOT NULL, id");
  q.bind(1, fingerprint).bind(2, code_version);
  return read_runs(q);
}

std::int64_t Store::finish_as_reused(std::int64_t run_id, const RunRecord& source) {
  Transaction t(*this);
  const std::int64_t origin = source.reused_from ? *source.reused_from : source.id;
  const std::string message = "reused the result of run " + std::to_string(origin) +
                              " (the same inputs; computed by " + source.code_version + ")";
  Stmt q(db_,
         "UPDATE runs SET state = 'completed', outcome = ?2, e_max = ?3, e_max_x = ?4, i_max = ?5, "
         "i_max_x = ?6, end_reason = ?7, message = ?8, run_dir = ?9, result_path = ?10, "
         "code_version = ?11, ended_at = ?12, wall_seconds = NULL, exit_code = NULL, "
         "fingerprint = ?13, reused_from = ?14 WHERE id = ?1 AND state = 'running'");
  q.bind(1, run_id).bind(2, source.outcome).bind(3, source.e_max).bind(4, source.e_max_x).bind(5, source.i_max)
      .bind(6, source.i_max_x).bind(7, source.end_reason).bind(8, message).bind(9, source.run_dir)
      .bind(10, source.result_path).bind(11, source.code_version).bind(12, utc_now_iso8601())
      .bind(13, source.fingerprint).bind(14, origin);
  q.run();
  t.commit();
  return origin;
}

void Store::requeue_run(std::int64_t run_id) {
  Transaction t(*this);
  Stmt q(db_, "UPDATE runs SET state = 'pending', executor_handle = '' WHERE id = ?1 AND state = 'running'");
  q.bind(1, run_id).run();
  t.commit();
}

void Store::cancel_run(std::int64_t run_id) {
  Transaction t(*this);
  Stmt q(db_, "UPDATE runs SET state = 'cancelled' WHERE id = ?1 AND state = 'pending'");
  q.bind(1, run_id).run();
  t.commit();
}

// --- read-only queries -----------------------------------------------------

Table Store::query(const std::string& sql, const std::vector<Cell>& params) {
  const char* tail = nullptr;
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &raw, &tail) != SQLITE_OK)
    throw Error(std::string("bad SQL: ") + sqlite3_errmsg(db_));
  std::unique_ptr<sqlite3_stmt, int (*)(sqlite3_stmt*)> st(raw, sqlite3_finalize);
  if (!raw) throw Error("empty SQL statement");
  for (const char* p = tail; p && *p; ++p)
    if (*p != ' ' && *p != '\n' && *p != '\t' && *p != '\r' && *p != ';')
      throw Error("only one SQL statement is allowed");
  // The guard the task asks for, independent of how the file was opened.
  if (!sqlite3_stmt_readonly(raw)) throw Error("only read-only statements are allowed");
  for (std::size_t i = 0; i < params.size(); ++i) {
    const int k = static_cast<int>(i + 1);
    const Cell& c = params[i];
    int rc = SQLITE_OK;
    if (std::holds_alternative<std::int64_t>(c)) rc = sqlite3_bind_int64(raw, k, std::get<std::int64_t>(c));
    else if (std::holds_alternative<double>(c)) rc = sqlite3_bind_double(raw, k, std::get<double>(c));
    else if (std::holds_alternative<std::string>(c)) {
      const auto& s = std::get<std::string>(c);
      rc = sqlite3_bind_text(raw, k, s.data(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
    } else rc = sqlite3_bind_null(raw, k);
    if (rc != SQLITE_OK) throw Error(std::string("cannot bind: ") + sqlite3_errmsg(db_));
  }
  Table t;
  const int n = sqlite3_column_count(raw);
  for (int c = 0; c < n; ++c) t.columns.emplace_back(sqlite3_column_name(raw, c));
  for (;;) {
    const int rc = sqlite3_step(raw);
    if (rc == SQLITE_DONE) break;
    if (rc != SQLITE_ROW) throw Error(std::string("query failed: ") + sqlite3_errmsg(db_));
    std::vector<Cell> row;
    row.reserve(static_cast<std::size_t>(n));
    for (int c = 0; c < n; ++c) {
      switch (sqlite3_column_type(raw, c)) {
        case SQLITE_INTEGER: row.emplace_back(static_cast<std::int64_t>(sqlite3_column_int64(raw, c))); break;
        case SQLITE_FLOAT: row.emplace_back(sqlite3_column_double(raw, c)); break;
        case SQLITE_NULL: row.emplace_back(std::monostate{}); break;
        default: {
          const auto* p = sqlite3_column_text(raw, c);
          row.emplace_back(std::string(reinterpret_cast<const char*>(p),
                                       static_cast<std::size_t>(sqlite3_column_bytes(raw, c))));
        }
      }
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::vector<std::tuple<std::string, double, int>> Store::wall_seconds_by_resolution(CostClass cost_class) {
  const std::string preset =
      schema_ >= 3 ? "CASE r.check_resolution WHEN '' THEN se.resolution ELSE r.check_resolution END"
                   : "se.resolution";
  Stmt q(db_, "SELECT " + preset + " AS preset, avg(r.wall_seconds), count(*) FROM runs r JOIN series se ON "
                  "se.id = r.series_id WHERE r.state = 'completed' AND r.wall_seconds IS NOT NULL AND " +
                  std::string(cost_class == CostClass::PaperWall    ? "se.wall_type NOT IN ('', 'none')"
                              : cost_class == CostClass::DebrisOnly ? "se.wall_type = 'none'"
                                                                    : "se.wall_type = ''") +
                  " GROUP BY preset ORDER BY preset");
  std::vector<std::tuple<std::string, double, int>> out;
  while (q.step()) out.emplace_back(q.text(0), q.real(1), q.i32(2));
  return out;
}

Table Store::select_view(const std::string& view, const std::vector<Condition>& where) {
  static const char* kViews[] = {"series_view", "runs_view", "limits_view", "checks_view"};
  bool known = false;
  for (const char* v : kViews) known = known || view == v;
  if (!known) throw Error("unknown view " + view);
  if (view == "checks_view" && schema_ < 3)
    throw Error(path_ + " is at schema version " + std::to_string(schema_) +
                ", before resolution checks: it has no checks_view (a `whipple run` or "
                "`whipple converge` on it migrates it)");
  const Table head = query("SELECT * FROM " + view + " LIMIT 0");
  std::string sql = "SELECT * FROM " + view;
  std::vector<Cell> params;
  for (std::size_t i = 0; i < where.size(); ++i) {
    const Condition& c = where[i];
    bool col_ok = false;
    for (const auto& h : head.columns) col_ok = col_ok || h == c.column;
    if (!col_ok) {
      std::string list;
      for (const auto& h : head.columns) list += (list.empty() ? "" : ", ") + h;
      throw Error("unknown column `" + c.column + "` (columns: " + list + ")");
    }
    static const char* kOps[] = {"=", "!=", "<", "<=", ">", ">="};
    std::string op;
    for (const char* o : kOps)
      if (c.op == o) op = o;
    if (c.op == "~") op = "LIKE";
    if (op.empty()) throw Error("unknown operator `" + c.op + "`");
    sql += (i == 0 ? " WHERE " : " AND ");
    sql += "\"" + c.column + "\" " + op + " ?" + std::to_string(i + 1);
    params.push_back(c.value);
  }
  return query(sql, params);
}

}  // namespace whipple::db
