#pragma once
// The SQLite store of studies, their series and every run: the only place in
// whipple with SQL. It knows nothing of SPH: a run is its inputs (the series'
// fixed values and the searched value), its outcome and its provenance.
//
// Concurrency: WAL mode (readers never block the writer), a busy timeout on
// every connection, and BEGIN IMMEDIATE for every write transaction so two
// writers queue instead of deadlocking on a lock upgrade. Schema versions are
// PRAGMA user_version, raised by an ordered list of migrations.
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <variant>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace whipple::db {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One schema step: the SQL that takes user_version from version-1 to version.
struct Migration {
  int version;
  const char* description;
  const char* sql;
};
// The ordered list (migrations.cpp). Append only: never edit a shipped entry.
const std::vector<Migration>& migrations();
int latest_schema_version();

struct StudyRecord {
  std::int64_t id = 0;
  std::string name;
  std::string spec_hash;
  std::string spec_path;
  std::string spec_text;      // the study file as read, for provenance
  std::string created_at;     // ISO 8601 UTC
  std::string code_version;
  bool archived = false;
};

// A series: everything fixed but one variable, which is searched (kind
// "threshold") or swept over given values (kind "sweep", e.g. debris-only).
struct SeriesRecord {
  std::int64_t id = 0;
  std::int64_t study_id = 0;
  std::string key;            // unique within the study; derived from its inputs
  int ordinal = 0;            // order in the study file
  std::string kind;           // "threshold" | "sweep"
  std::string wall_type;      // "1", "2-A", ... or "none" (debris only)
  std::optional<double> wall_thickness_m;
  std::optional<double> projectile_mass_kg_per_m;
  std::optional<double> shield_thickness_m;
  std::optional<double> velocity_m_per_s;
  std::string variable;       // velocity | projectile_mass | shield_thickness | wall_thickness | a scenario key
  std::string variable_unit = "";   // the unit values are shown in ("km/s"; "" for a plain number)
  double variable_unit_si = 1;      // SI value of one variable_unit
  std::string failure_side = "above";  // above | below: where the variable makes failure likelier
  double bracket_lo = 0, bracket_hi = 0;   // SI
  double bound_lo = 0, bound_hi = 0;       // SI; widening stays inside
  double tolerance = 0;                    // SI
  std::string sweep_values;   // JSON list of SI values for a sweep
  std::string resolution;
  bool sp_is_failure = false;
  std::string inputs_json;    // the fixed inputs and extra --set pairs, for provenance
  // Result, derived from the runs and written back after each of them.
  std::string state = "pending";  // pending|searching|converged|no_limit|failed|done
  // Its search has ended (converged, no limit, inconsistent, failed, done):
  // its bracket and loads no longer change.
  bool ended() const { return state != "pending" && state != "searching"; }
  std::optional<double> bracket_safe, bracket_fail;   // current bracket, SI
  std::optional<double> threshold, threshold_uncertainty;
  std::optional<double> e_max_b, e_max_b_uncertainty;  // J/m²
  bool e_max_overlap = false;
  std::optional<double> i_max_b, i_max_b_uncertainty;  // N s/m²
  bool i_max_overlap = false;
  std::string message;
};

struct RunRecord {
  std::int64_t id = 0;
  std::int64_t series_id = 0;
  int seq = 0;                // order of creation within the series
  double value = 0;           // the searched variable, SI
  std::string state = "pending";  // pending|running|completed|failed
  int attempts = 0;           // attempts that ended in failure
  std::string outcome;        // P | SP | NP | "" (no wall)
  std::optional<double> e_max, e_max_x;   // J/m², m
  std::optional<double> i_max, i_max_x;   // N s/m², m; absent in older results
  std::string end_reason;     // settled | perforated | hard_limit | end_time | ... or ""
  std::string check_resolution;  // "": a run of the series' search; else a check run at this preset
  std::string message;
  std::string run_dir, result_path;
  std::string code_version, spec_hash, host, executor_handle;
  std::string started_at, ended_at;
  std::optional<double> wall_seconds;
  std::string solver_settings;  // the command line of the run
  std::optional<int> exit_code;
  std::string fingerprint;                 // of its inputs (docs/checkpoints.md); "" before schema 5
  std::optional<std::int64_t> reused_from;  // its result is that run's (docs/studies.md "Runs already computed")
};

// The end of one run, as the executor saw it.
struct RunEnd {
  bool completed = false;     // false: failed (diverged, crashed, time limit)
  std::string outcome;
  std::optional<double> e_max, e_max_x, wall_seconds;
  std::optional<double> i_max, i_max_x;
  std::string end_reason;
  std::string message;
  std::string result_path;
  std::string code_version;
  std::optional<int> exit_code;
  std::string ended_at;
  std::string executor_handle;  // kept when not empty
  std::string fingerprint;      // of the inputs the run read (result.json); kept when empty
};

// A result table of a read-only query.
using Cell = std::variant<std::monostate, std::int64_t, double, std::string>;
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<Cell>> rows;
};

enum class OpenMode { ReadWrite, ReadOnly };

// A series' own runs (its search or sweep) or its resolution check runs.
enum class RunKind { Search, Check };

class Store {
 public:
  // ReadWrite creates the file if needed and applies pending migrations.
  // ReadOnly never creates or changes anything; a missing file is an Error.
  static Store open(const std::string& path, OpenMode mode);
  Store(Store&&) noexcept;
  Store& operator=(Store&&) noexcept;
  ~Store();

  int schema_version();
  const std::string& path() const { return path_; }

  // --- studies ---
  std::optional<StudyRecord> find_study(const std::string& name);  // the current (not archived)
  std::vector<StudyRecord> studies();                               // current ones
  std::int64_t create_study(const StudyRecord& s);
  void archive_study(std::int64_t id);
  // The study file as last run: its text and path, where they changed but
  // not its hash (a comment, the report's threat, the checkpoint interval).
  void update_study_text(std::int64_t id, const std::string& spec_path, const std::string& spec_text);

  // --- series ---
  // Inserts the series unless one with its key exists; returns its id.
  std::int64_t ensure_series(const SeriesRecord& s);
  std::vector<SeriesRecord> series_of_study(std::int64_t study_id);
  void write_series_result(const SeriesRecord& s);

  // --- runs ---
  // Marks the run of this series at this value running (creating it if
  // absent), in one transaction; returns it. A completed or failed run is
  // returned unchanged. The orchestrator submits first and records after:
  // a crash in between leaves the run pending, and its process dies with
  // the orchestrator, so it is simply run again. A non-empty
  // check_resolution makes it a check run at that preset: its own row beside
  // the series' run at the same value.
  RunRecord start_run(std::int64_t series_id, double value, const std::string& run_dir,
                      const std::string& host, const std::string& handle,
                      const std::string& started_at, const std::string& spec_hash,
                      const std::string& solver_settings, const std::string& check_resolution = "");
  std::vector<RunRecord> runs_of_series(std::int64_t series_id, RunKind kind = RunKind::Search);
  std::vector<RunRecord> runs_of_study(std::int64_t study_id, RunKind kind = RunKind::Search);
  // The executor's handle of a running run (a cluster job id), recorded
  // right after submission so that a resumed study can adopt the job.
  void set_handle(std::int64_t run_id, const std::string& handle);
  // Records the end of a run; a failure goes back to pending while
  // attempts < max_attempts, else stays failed.
  void finish_run(std::int64_t run_id, const RunEnd& end, int max_attempts);
  // The fingerprint of a run's inputs, recorded when it starts.
  void set_fingerprint(std::int64_t run_id, const std::string& fingerprint);
  // Completed runs of any study in this store, archived ones too, whose
  // inputs had this fingerprint and, unless code_version is "", that were
  // computed by that version: first those computed, then those reused,
  // oldest first.
  std::vector<RunRecord> completed_runs_with_fingerprint(const std::string& fingerprint,
                                                         const std::string& code_version);
  // Completes a running run with the result of source (the same inputs):
  // its outcome, loads, end reason, result file and directory, and
  // reused_from naming the run that computed it (returned; the message
  // names it too). No wall time: it cost none.
  std::int64_t finish_as_reused(std::int64_t run_id, const RunRecord& source);
  // Back to pending: a run interrupted by the orchestrator (not its own fault).
  void requeue_run(std::int64_t run_id);
  // Every run of the study left "running" by a process that is gone.
  std::vector<RunRecord> running_runs(std::int64_t study_id, RunKind kind = RunKind::Search);
  void cancel_run(std::int64_t run_id);   // a pending run no longer needed

  // Which runs a cost figure is of: paper-kind series with a wall, paper-kind
  // series without one (`wall_type: none`: debris only, about a tenth of the
  // cost), or the others (`whipple:` studies, whose shots cost differently).
  enum class CostClass { PaperWall, DebrisOnly, Whipple };
  // Mean wall time and count of completed runs per resolution preset (a
  // check run counts at its own preset) of one cost class, for the cost
  // estimate of `whipple plan`.
  std::vector<std::tuple<std::string, double, int>> wall_seconds_by_resolution(
      CostClass cost_class = CostClass::PaperWall);

  // --- read-only SQL for status and query ---
  // One of the views (series_view, runs_view, limits_view, checks_view) filtered by
  // conditions `column op value`; columns are checked against the view and
  // values are bound, never pasted into the SQL.
  struct Condition {
    std::string column;
    std::string op;   // = != < <= > >= ~ (~ is LIKE)
    Cell value;
  };
  Table select_view(const std::string& view, const std::vector<Condition>& where);
  // Only statements SQLite reports read-only are run (sqlite3_stmt_readonly).
  Table query(const std::string& sql, const std::vector<Cell>& params = {});

 private:
  Store() = default;
  void migrate();
  void exec(const char* sql);
  // The column lists and run filters of this file's schema: a store opened
  // read-only is not migrated, and its runs simply lack the newer columns.
  std::string series_columns() const;
  std::string run_columns() const;
  // The study's runs of this kind whose row meets condition (SQL ending in
  // "AND ", or empty), by series and sequence.
  std::vector<RunRecord> study_runs_where(std::int64_t study_id, RunKind kind, const std::string& condition);
  std::string run_kind_filter(RunKind kind) const;
  sqlite3* db_ = nullptr;
  std::string path_;
  bool read_only_ = false;
  int schema_ = 0;
  friend class Transaction;
};

// BEGIN IMMEDIATE ... COMMIT; rolls back if not committed.
class Transaction {
 public:
  explicit Transaction(Store& s);
  ~Transaction();
  void commit();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;

 private:
  Store& s_;
  bool done_ = false;
};

std::string utc_now_iso8601();

}  // namespace whipple::db
