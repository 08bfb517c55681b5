#include "study/cli/study_commands.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "study/search/converge.h"
#include "study/search/predict.h"
#include "study/executors/executor.h"
#include "study/input/input_error.h"
#include "study/search/orchestrator.h"
#include "study/search/planner.h"
#include "study/input/study_spec.h"

namespace whipple::study {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void exit_with(int status, const std::string& message) {
  if (!message.empty()) std::fprintf(stderr, "whipple: error: %s\n", message.c_str());
  throw CLI::RuntimeError(status);
}

std::string cell_text(const db::Cell& c) {
  if (std::holds_alternative<std::int64_t>(c)) return std::to_string(std::get<std::int64_t>(c));
  if (std::holds_alternative<double>(c)) {
    char b[40];
    std::snprintf(b, sizeof b, "%.10g", std::get<double>(c));
    return b;
  }
  if (std::holds_alternative<std::string>(c)) return std::get<std::string>(c);
  return "";
}

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (unsigned char ch : s) {
    switch (ch) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\r': o += "\\r"; break;
      case '\t': o += "\\t"; break;
      default:
        if (ch < 0x20) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", ch);
          o += b;
        } else {
          o += static_cast<char>(ch);
        }
    }
  }
  return o + "\"";
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string o = "\"";
  for (char ch : s) o += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return o + "\"";
}

}  // namespace

void write_table(std::ostream& out, const db::Table& t, TableFormat f) {
  switch (f) {
    case TableFormat::Csv: {
      for (std::size_t c = 0; c < t.columns.size(); ++c) out << (c ? "," : "") << csv_field(t.columns[c]);
      out << "\n";
      for (const auto& row : t.rows) {
        for (std::size_t c = 0; c < row.size(); ++c) out << (c ? "," : "") << csv_field(cell_text(row[c]));
        out << "\n";
      }
      return;
    }
    case TableFormat::Json: {
      out << "[";
      for (std::size_t r = 0; r < t.rows.size(); ++r) {
        out << (r ? ",\n " : "\n ") << "{";
        for (std::size_t c = 0; c < t.columns.size(); ++c) {
          out << (c ? ", " : "") << json_string(t.columns[c]) << ": ";
          const db::Cell& v = t.rows[r][c];
          if (std::holds_alternative<std::monostate>(v)) out << "null";
          else if (std::holds_alternative<std::string>(v)) out << json_string(std::get<std::string>(v));
          else if (std::holds_alternative<double>(v) && !std::isfinite(std::get<double>(v))) out << "null";
          else {
            if (std::holds_alternative<double>(v)) {
              char b[40];
              std::snprintf(b, sizeof b, "%.17g", std::get<double>(v));
              out << b;
            } else {
              out << cell_text(v);
            }
          }
        }
        out << "}";
      }
      out << (t.rows.empty() ? "]\n" : "\n]\n");
      return;
    }
    case TableFormat::Table: {
      std::vector<std::size_t> w(t.columns.size(), 0);
      for (std::size_t c = 0; c < t.columns.size(); ++c) w[c] = t.columns[c].size();
      std::vector<std::vector<std::string>> text;
      for (const auto& row : t.rows) {
        std::vector<std::string> r;
        for (std::size_t c = 0; c < row.size(); ++c) {
          std::string s = cell_text(row[c]);
          for (auto& ch : s)
            if (ch == '\n') ch = ' ';
          w[c] = std::max(w[c], s.size());
          r.push_back(std::move(s));
        }
        text.push_back(std::move(r));
      }
      auto line = [&](const std::vector<std::string>& r) {
        for (std::size_t c = 0; c < r.size(); ++c) {
          out << r[c];
          if (c + 1 < r.size()) out << std::string(w[c] - r[c].size() + 2, ' ');
        }
        out << "\n";
      };
      line(t.columns);
      for (const auto& r : text) line(r);
      out << "(" << t.rows.size() << " row" << (t.rows.size() == 1 ? "" : "s") << ")\n";
      return;
    }
  }
}

db::Store::Condition parse_condition(const std::string& text) {
  static const char* kOps[] = {"!=", "<=", ">=", "=", "<", ">", "~"};
  std::size_t best = std::string::npos;
  std::string op;
  for (const char* o : kOps) {
    const std::size_t at = text.find(o);
    if (at != std::string::npos && (at < best || (at == best && std::string(o).size() > op.size()))) {
      best = at;
      op = o;
    }
  }
  if (best == std::string::npos || best == 0)
    throw std::invalid_argument("expected `column OP value` with OP one of = != < <= > >= ~, got `" +
                                text + "`");
  auto trim = [](std::string s) {
    while (!s.empty() && s.front() == ' ') s.erase(s.begin());
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
  };
  db::Store::Condition c;
  c.column = trim(text.substr(0, best));
  c.op = op;
  const std::string v = trim(text.substr(best + op.size()));
  // A number compares as a number; anything else as text.
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (!v.empty() && end == v.c_str() + v.size() && op != "~") {
    const bool integral = v.find_first_of(".eE") == std::string::npos && std::abs(d) < 9e15;
    if (integral) c.value = static_cast<std::int64_t>(std::llround(d));
    else c.value = d;
  } else {
    c.value = v;
  }
  return c;
}

namespace {

struct StudyCli {
  std::string study_file;
  std::string db = "whipple.db";
  int jobs = 0;             // 0: one per series that can run, up to the cores
  int threads_per_job = 0;  // 0: the cores left over
  bool new_study = false;
  std::string executor = "local";
  bool quiet = false;
  std::string runs_dir;
  bool converge = false;
  std::string reuse = "same-version";
  // --executor slurm
  std::string partition, account, time_limit;
  int max_concurrent = 32;
  std::vector<std::string> sbatch_args;
};

// sbatch options the SLURM executor sets itself: the job's identity (name,
// comment), its script, output and array are how whipple finds its runs.
const char* reserved_sbatch_option(const std::string& a) {
  static const char* kReserved[] = {"--job-name", "-J", "--comment", "--array", "-a", "--output", "-o",
                                    "--error", "-e", "--parsable", "--wrap", "--chdir", "-D",
                                    "--requeue", "--cpus-per-task", "-c", "--ntasks", "-n"};
  for (const char* r : kReserved) {
    const std::string o = r;
    if (a == o || a.rfind(o + "=", 0) == 0 || (o.size() == 2 && a.size() > 2 && a.rfind(o, 0) == 0)) return r;
  }
  return nullptr;
}

// SLURM jobs of a study: the live state of those the store has running
// (squeue), the stored end of the others.
void print_slurm_jobs(std::ostream& out, db::Store& store, const db::StudyRecord& study) {
  const auto runs = store.runs_of_study(study.id);
  std::vector<const db::RunRecord*> jobs;
  bool live_needed = false;
  for (const auto& r : runs)
    if (r.executor_handle.rfind("slurm:", 0) == 0) {
      jobs.push_back(&r);
      live_needed = live_needed || r.state == "running";
    }
  if (jobs.empty()) return;
  std::map<std::string, SlurmJob> queue;
  std::string live_error;
  if (live_needed) {
    try {
      queue = slurm_queue();
    } catch (const ExecutorError& e) {
      live_error = e.what();
    }
  }
  std::map<std::string, std::vector<std::string>> by;  // queued|running|done|failed → "JOB (run N ...)"
  for (const auto* r : jobs) {
    const std::string id = r->executor_handle.substr(6);
    std::string cat, note;
    if (r->state == "completed") {
      cat = "done";
    } else if (r->state == "failed" || (r->state == "pending" && r->attempts > 0)) {
      cat = "failed";
      note = r->state == "pending" ? "will retry: " : "";
      note += r->message;
    } else if (r->state == "running") {
      const SlurmJob* q = slurm_find(queue, id);
      if (!live_error.empty()) {
        cat = "running";
        note = "squeue unreachable";
      } else if (!q) {
        cat = "running";
        note = "unknown to squeue";
      } else if (q->state == "RUNNING" || q->state == "COMPLETING") {
        cat = "running";
      } else if (slurm_state_final(q->state)) {
        cat = q->state == "COMPLETED" ? "done" : "failed";
        note = q->state + ", not yet taken in";
      } else {
        cat = "queued";
        if (q->state != "PENDING") note = q->state;
      }
    } else {
      continue;  // cancelled: no job
    }
    std::string item = id + " (run " + std::to_string(r->id);
    if (!note.empty()) {
      if (note.size() > 120) note = note.substr(0, 120) + "…";
      item += ": " + note;
    }
    by[cat].push_back(item + ")");
  }
  out << "  SLURM jobs:";
  for (const char* c : {"queued", "running", "done", "failed"}) out << " " << c << " " << by[c].size();
  if (!live_error.empty()) out << "  (live state unknown: " << live_error << ")";
  out << "\n";
  for (const char* c : {"queued", "running", "done", "failed"}) {
    if (by[c].empty()) continue;
    out << "    " << c << ":";
    for (const auto& i : by[c]) out << " " << i;
    out << "\n";
  }
}

StudyRunOptions run_options(const StudyCli& o) {
  StudyRunOptions opt;
  opt.db_path = o.db;
  opt.jobs = o.jobs;
  opt.threads_per_job = o.threads_per_job;
  opt.new_study = o.new_study;
  opt.executor = o.executor;
  opt.runs_dir = o.runs_dir;
  opt.quiet = o.quiet;
  opt.converge = o.converge;
  opt.reuse = o.reuse;
  return opt;
}

// Runs a command that writes the store and maps its errors onto exit
// statuses: refused input 2; a busy database, an executor that cannot work
// and a store error 1 (db_error_status where the store is the input).
template <class F>
void run_command(F&& f, int db_error_status = 1) {
  int status = 0;
  try {
    status = f();
  } catch (const StudyChangedError& e) {
    exit_with(2, e.what());
  } catch (const ConvergeInputError& e) {
    exit_with(2, e.what());
  } catch (const StudyBusyError& e) {
    exit_with(1, e.what());
  } catch (const ExecutorError& e) {
    exit_with(1, e.what());
  } catch (const db::Error& e) {
    exit_with(db_error_status, e.what());
  }
  if (status != 0) throw CLI::RuntimeError(status);
}

void add_common(CLI::App* cmd, StudyCli& o) {
  cmd->add_option("--db", o.db, "SQLite database of studies and runs (default: whipple.db)");
  cmd->add_option("--jobs,-j", o.jobs,
                  "Simulations at the same time (default: one per series that can run, up to the cores)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--threads-per-job", o.threads_per_job,
                  "Threads of each simulation (default: the cores left over, cores / jobs)")
      ->check(CLI::Range(1, 1024));
}

void add_reuse(CLI::App* cmd, StudyCli& o) {
  cmd->add_option("--reuse", o.reuse,
                  "A run whose inputs (scenario, layup, the materials it uses, options, preset) were computed "
                  "before in this database takes that result: same-version (default) only from runs of this "
                  "code version, any-version from any, off never (docs/studies.md \"Runs already computed\")")
      ->check(CLI::IsMember({"same-version", "any-version", "off"}));
}

}  // namespace

void register_plan(CLI::App& app) {
  auto o = std::make_shared<StudyCli>();
  CLI::App* cmd = app.add_subcommand(
      "plan", "Dry run of a study: its series, the most runs each search can take, an estimated cost. Writes nothing.");
  cmd->add_option("study", o->study_file, "Study file (YAML; docs/studies.md)")->required();
  add_common(cmd, *o);
  add_reuse(cmd, *o);
  cmd->callback([o]() {
    const StudySpec spec = load_study(o->study_file);
    CostModel model = default_cost_model(spec.scenario_kind);
    StudyRunOptions split = run_options(*o);
    split.quiet = true;
    // Past runs of studies of the same kind calibrate the estimate, and runs
    // already computed cost nothing; read only, and only if the file exists.
    std::vector<SeriesPlan> plan;
    try {
      if (fs::exists(o->db)) {
        db::Store store = db::Store::open(o->db, db::OpenMode::ReadOnly);
        calibrate_from_store(model, store);
        plan = plan_study(spec, model);
        count_computed_runs(plan, spec, store, o->reuse, executor_code_version(split));
      }
    } catch (const db::Error& e) {
      std::fprintf(stderr, "whipple: warning: %s; using default cost estimates, runs computed before not counted\n",
                   e.what());
      model = default_cost_model(spec.scenario_kind);
      plan.clear();
    }
    if (plan.empty()) plan = plan_study(spec, model);
    split = with_default_split(split, static_cast<int>(spec.series.size()), usable_cores(), nullptr);
    print_plan(std::cout, spec, plan, model, split.jobs, split.threads_per_job);
  });
}

void register_run(CLI::App& app) {
  auto o = std::make_shared<StudyCli>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Run a study, or resume it: finished runs are kept, runs left running are run again.");
  cmd->add_option("study", o->study_file, "Study file (YAML; docs/studies.md)")->required();
  add_common(cmd, *o);
  cmd->add_flag("--new,--force-new", o->new_study,
                "The study file changed: archive the stored study of this name and start afresh");
  cmd->add_option("--executor", o->executor,
                  "local (default): `whipple simulate` processes; slurm: one SLURM batch job per run "
                  "(docs/studies.md \"SLURM\"); fake: a synthetic law, for testing only")
      ->check(CLI::IsMember({"local", "slurm", "fake"}));
  cmd->add_option("--runs-dir", o->runs_dir,
                  "Root of the run directories (default: FILE.runs beside the database); with "
                  "--executor slurm, on a file system the nodes share");
  auto* partition = cmd->add_option("--partition", o->partition, "slurm: the partition of the jobs");
  auto* account = cmd->add_option("--account", o->account, "slurm: the account the jobs are charged to");
  auto* time_limit = cmd->add_option("--time-limit", o->time_limit,
                                     "slurm: each job's time limit, e.g. 2h, 30min, 1-00:00:00 "
                                     "(default: the study's run_time_limit, else the partition's)");
  auto* max_concurrent = cmd->add_option("--max-concurrent", o->max_concurrent,
                                         "slurm: jobs queued or running at once (default 32)")
                             ->check(CLI::Range(1, 100000));
  auto* sbatch_arg = cmd->add_option("--sbatch-arg", o->sbatch_args,
                                     "slurm: one more sbatch option, as --sbatch-arg=--qos=long; repeatable");
  cmd->add_flag("--quiet,-q", o->quiet, "Print only errors and the final status");
  add_reuse(cmd, *o);
  cmd->add_flag("--converge", o->converge,
                "Once every series has ended, rerun the two runs that bracket each converged threshold at "
                "the next finer resolution preset (as `whipple converge`); local or fake executor");
  auto* jobs = cmd->get_option("--jobs");
  cmd->callback([o, partition, account, time_limit, max_concurrent, sbatch_arg, jobs]() {
    // Options checked before anything is read or written: exit 2.
    SlurmOptions slurm;
    if (o->executor == "slurm" && o->converge)
      exit_with(2, "--converge runs its checks with the local (or fake) executor; run the study with --executor "
                   "slurm, then `whipple converge` where the database is");
    if (o->executor == "slurm") {
      if (jobs->count() > 0)
        exit_with(2, "--jobs is for local runs; with --executor slurm, --max-concurrent limits the jobs queued or running");
      if (!o->time_limit.empty()) {
        try {
          slurm.time_limit_s = parse_slurm_time(o->time_limit);
        } catch (const std::invalid_argument& e) {
          exit_with(2, std::string("--time-limit: ") + e.what());
        }
      }
      for (const auto& a : o->sbatch_args) {
        if (a.empty() || a[0] != '-') exit_with(2, "--sbatch-arg `" + a + "`: expected an sbatch option, e.g. --sbatch-arg=--qos=long");
        if (const char* r = reserved_sbatch_option(a))
          exit_with(2, "--sbatch-arg `" + a + "`: whipple sets " + r + " itself (it identifies the study's jobs)");
      }
      slurm.partition = o->partition;
      slurm.account = o->account;
      slurm.max_concurrent = o->max_concurrent;
      slurm.sbatch_args = o->sbatch_args;
    } else {
      for (const CLI::Option* x : {partition, account, time_limit, max_concurrent, sbatch_arg})
        if (x->count() > 0) exit_with(2, x->get_name() + " goes with --executor slurm");
    }
    const StudySpec spec = load_study(o->study_file);  // InputError: exit 2, nothing written
    StudyRunOptions opt = run_options(*o);
    opt.slurm = slurm;
    run_command([&] { return run_study(spec, opt, std::cout); });
  });
}

void register_converge(CLI::App& app) {
  auto o = std::make_shared<StudyCli>();
  auto ids = std::make_shared<std::vector<std::int64_t>>();
  CLI::App* cmd = app.add_subcommand(
      "converge", "Resolution check: rerun the two runs that bracket each converged series' threshold at the "
                  "next finer preset (coarse -> default -> fine), stored as check runs. Resumes where it stopped.");
  add_common(cmd, *o);
  cmd->add_option("--series", *ids, "Only these series (ids as `whipple query series` lists them); repeatable");
  cmd->add_option("--executor", o->executor, "local (default): `whipple simulate` processes; fake: testing only")
      ->check(CLI::IsMember({"local", "fake"}));
  cmd->add_option("--runs-dir", o->runs_dir, "Root of the run directories (default: FILE.runs beside the database)");
  cmd->add_flag("--quiet,-q", o->quiet, "Print only errors and the checks' summary");
  add_reuse(cmd, *o);
  auto dry_run = std::make_shared<bool>(false);
  cmd->add_flag("--dry-run", *dry_run,
                "List the check runs still to run and their estimated cost (as `whipple plan`); writes nothing");
  cmd->callback([o, ids, dry_run]() {
    const StudyRunOptions opt = run_options(*o);
    if (*dry_run) run_command([&] { return converge_dry_run(opt, *ids, std::cout); });
    else run_command([&] { return converge(opt, *ids, std::cout); });
  });
}

void register_cancel(CLI::App& app) {
  auto o = std::make_shared<StudyCli>();
  auto study = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "cancel", "Stop a study: its `whipple run`, and its SLURM jobs (scancel); their runs go back to the "
                "queue, so `whipple run` resumes the study.");
  cmd->add_option("--db", o->db, "SQLite database (default: whipple.db)");
  cmd->add_option("--study", *study, "Only this study (default: every current study)");
  cmd->callback([o, study]() {
    run_command([&] { return cancel_study(o->db, *study, std::cout); }, 2);
  });
}

void register_status(CLI::App& app) {
  auto o = std::make_shared<StudyCli>();
  auto study = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "status", "Per series: state, bracket, runs, threshold, E_max,b and I_max,b, which of them separate the "
                "outcomes, the resolution check; runs per state. Read-only.");
  cmd->add_option("--db", o->db, "SQLite database (default: whipple.db)");
  cmd->add_option("--study", *study, "Only this study (default: all current studies)");
  cmd->callback([o, study]() {
    try {
      db::Store store = db::Store::open(o->db, db::OpenMode::ReadOnly);
      bool any = false;
      for (const auto& s : store.studies()) {
        if (!study->empty() && s.name != *study) continue;
        if (any) std::cout << "\n";
        print_status(std::cout, store, s);
        print_slurm_jobs(std::cout, store, s);
        any = true;
      }
      if (!any) exit_with(study->empty() ? 0 : 2,
                          study->empty() ? "" : "no study `" + *study + "` in " + o->db);
    } catch (const db::Error& e) {
      exit_with(2, e.what());
    }
  });
}

void register_predict(CLI::App& app) {
  auto o = std::make_shared<StudyCli>();
  auto study = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "predict", "Predict threats' verdicts on the study's walls from their debris-only runs (docs/studies.md "
                 "\"Predicting from debris-only runs\"); scored against full runs where the store has them. Read-only.");
  cmd->add_option("--db", o->db, "SQLite database (default: whipple.db)");
  cmd->add_option("--study", *study, "Only this study (default: all current studies)");
  cmd->callback([o, study]() {
    try {
      const int rc = predict_command(o->db, *study, std::cout);
      if (rc != 0) exit_with(rc, "no study `" + *study + "` in " + o->db);
    } catch (const db::Error& e) {
      exit_with(2, e.what());
    }
  });
}

void register_query(CLI::App& app) {
  struct Q {
    std::string db = "whipple.db";
    std::string what;
    std::vector<std::string> where;
    std::string format = "table";
    std::string sql;
  };
  auto q = std::make_shared<Q>();
  CLI::App* cmd = app.add_subcommand(
      "query", "Read the store: series, runs, limits or checks, filtered by --where, as a table, CSV or JSON; "
               "or any read-only SQL with --sql. Read-only.");
  cmd->add_option("--db", q->db, "SQLite database (default: whipple.db)");
  cmd->add_option("what", q->what, "series | runs | limits | checks")
      ->check(CLI::IsMember({"series", "runs", "limits", "checks"}));
  cmd->add_option("--where,-w", q->where,
                  "A condition `column OP value` (OP: = != < <= > >= ~ for LIKE); repeat to AND them");
  cmd->add_option("--format,-f", q->format, "table (default), csv or json")
      ->check(CLI::IsMember({"table", "csv", "json"}));
  cmd->add_option("--sql", q->sql, "A read-only SQL statement (SELECT ...) over the tables and views");
  cmd->callback([q]() {
    if (q->sql.empty() == q->what.empty())
      exit_with(2, "give either series|runs|limits|checks or --sql \"SELECT ...\"");
    if (!q->sql.empty() && !q->where.empty()) exit_with(2, "--where goes with series|runs|limits|checks, not --sql");
    const TableFormat f = q->format == "csv" ? TableFormat::Csv
                          : q->format == "json" ? TableFormat::Json : TableFormat::Table;
    try {
      db::Store store = db::Store::open(q->db, db::OpenMode::ReadOnly);
      db::Table t;
      if (!q->sql.empty()) {
        t = store.query(q->sql);
      } else {
        std::vector<db::Store::Condition> conds;
        for (const auto& w : q->where) {
          try {
            conds.push_back(parse_condition(w));
          } catch (const std::invalid_argument& e) {
            exit_with(2, std::string("--where: ") + e.what());
          }
        }
        t = store.select_view(q->what + "_view", conds);
      }
      write_table(std::cout, t, f);
    } catch (const db::Error& e) {
      exit_with(2, e.what());
    }
  });
}

}  // namespace whipple::study
