#include "study/search/orchestrator.h"

#include <sched.h>

#include <thread>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <new>
#include <ostream>
#include <thread>

#include "db/store.h"
#include "solver/output/run_summary.h"
#include "study/search/converge.h"
#include "study/search/db_lock.h"
#include "study/search/planner.h"
#include "study/input/units.h"
#include "study/search/run_driver.h"

namespace whipple::study {

namespace fs = std::filesystem;

namespace {

bool result_changed(const db::SeriesRecord& r, const SeriesProgress& p) {
  return p.state != r.state || p.safe != r.bracket_safe || p.fail != r.bracket_fail ||
         p.threshold != r.threshold || p.e_max_b.value != r.e_max_b ||
         p.e_max_b.half_gap != r.e_max_b_uncertainty || p.e_max_b.overlap != r.e_max_overlap ||
         p.i_max_b.value != r.i_max_b || p.i_max_b.half_gap != r.i_max_b_uncertainty ||
         p.i_max_b.overlap != r.i_max_overlap || p.message != r.message;
}

// The study's searches and sweeps: one item per series, derived from its
// own runs and written back to its row whenever its result changes.
class SearchPlan final : public DrivePlan {
 public:
  SearchPlan(const StudySpec& spec, const StudyRunOptions& opt) : spec_(spec), opt_(opt) {}

  void add(const SeriesSpec& s, const db::SeriesRecord& rec) {
    specs_.push_back(&s);
    progress_.emplace_back();
    DriveItem it;
    it.rec = rec;
    it.label = rec.key;
    it.state = rec.state;
    items.push_back(std::move(it));
  }
  const SeriesProgress& progress(std::size_t i) const { return progress_[i]; }

  std::string refresh(db::Store& store, std::size_t i) override {
    DriveItem& it = items[i];
    it.runs = store.runs_of_series(it.rec.id);
    const SeriesProgress p = derive_progress(it.rec, it.runs, same_wall_guide(store, it.rec));
    progress_[i] = p;
    it.wanted = p.next;
    it.state = p.state;
    it.terminal = p.terminal();
    // A finished series may be what later series on its wall wait for.
    if (it.terminal)
      for (auto& other : items)
        if (!other.terminal && &other != &it) other.dirty = true;
    // Pending rows no longer needed (none in a plain search; kept honest).
    if (p.terminal())
      for (const auto& r : it.runs)
        if (r.state == "pending") store.cancel_run(r.id);
    if (!result_changed(it.rec, p)) return "";
    apply_progress(it.rec, p);
    store.write_series_result(it.rec);
    return event(i);
  }

  RunRequest request(std::size_t i, const db::RunRecord& run) const override {
    RunRequest q;
    q.run_id = run.id;
    q.attempt = run.attempts;
    q.run_dir = run.run_dir;
    q.scenario = spec_.scenario;
    q.overrides = run_overrides(*specs_[i], run.value);
    q.threads = opt_.threads_per_job;
    q.time_limit_s = spec_.run_time_limit_s;
    q.checkpoint_every_s = spec_.checkpoint_every_s;
    return q;
  }

  // Runs the remaining search would still take, for the ETA.
  int remaining(std::size_t i) const override {
    const auto& p = progress_[i];
    const db::SeriesRecord& rec = items[i].rec;
    if (p.terminal()) return 0;
    if (rec.kind == "sweep") return static_cast<int>(sweep_values(rec).size()) - p.completed;
    const SearchSettings s = search_settings(rec);
    double width = std::abs(s.hi - s.lo);
    int n = 0;
    if (p.safe && p.fail) width = std::abs(*p.fail - *p.safe);
    else n = static_cast<int>(p.next.size());
    for (; width > s.tolerance; width *= 0.5) ++n;
    return n;
  }

 private:
  std::string bracket_text(std::size_t i) const {
    const db::SeriesRecord& rec = items[i].rec;
    const StudyVariable v = variable_of(rec);
    const auto& p = progress_[i];
    if (rec.kind == "sweep")
      return std::to_string(p.completed) + "/" + std::to_string(sweep_values(rec).size()) + " values";
    auto f = [&](const std::optional<double>& x) { return x ? format_value(v, *x) : std::string("?"); };
    return v.name + " safe " + f(p.safe) + ", fails " + f(p.fail);
  }

  std::string event(std::size_t i) const {
    const auto& p = progress_[i];
    std::string ev = items[i].rec.key + ": " + p.state;
    const std::string b = bracket_text(i);
    if (!b.empty()) ev += " (" + b + ")";
    if (p.threshold) {
      const StudyVariable v = variable_of(items[i].rec);
      ev += ", threshold " + format_value(v, *p.threshold) + " ± " + format_value(v, *p.threshold_uncertainty);
    }
    if (!p.message.empty()) ev += ": " + p.message;
    return ev;
  }

  const StudySpec& spec_;
  const StudyRunOptions& opt_;
  std::vector<const SeriesSpec*> specs_;
  std::vector<SeriesProgress> progress_;
};

// The study's row: refuses a changed file under the same name, unless asked
// for a new study (the stored one is archived).
db::StudyRecord register_study(db::Store& store, const StudySpec& spec, const StudyRunOptions& opt,
                               std::ostream& out) {
  std::optional<db::StudyRecord> study = store.find_study(spec.name);
  if (study && study->spec_hash != spec.hash) {
    if (!opt.new_study)
      throw StudyChangedError(
          "study `" + spec.name + "` in " + opt.db_path + " was run from a different study file (" +
          study->spec_path + ", hash " + study->spec_hash.substr(0, 12) + "; this file " +
          spec.hash.substr(0, 12) +
          "). Rename the study, or pass --new to archive the stored one and start afresh.");
    store.archive_study(study->id);
    study.reset();
  }
  if (study) {
    if (!opt.quiet) out << "study " << spec.name << ": resuming from " << opt.db_path << "\n";
    // Same hash, other text (a comment, the threat): the store keeps the file as last run.
    if (study->spec_text != spec.text || study->spec_path != spec.file) {
      store.update_study_text(study->id, spec.file, spec.text);
      study = store.find_study(spec.name);
    }
    return *study;
  }
  db::StudyRecord r;
  r.name = spec.name;
  r.spec_hash = spec.hash;
  r.spec_path = spec.file;
  r.spec_text = spec.text;
  r.code_version = solver::output::version_string();
  r.id = store.create_study(r);
  if (!opt.quiet) out << "study " << spec.name << ": new, " << spec.series.size() << " series\n";
  return *store.find_study(spec.name);
}

// Every series of the spec in the store and in the plan, in the file's order.
void add_series(db::Store& store, const StudySpec& spec, const db::StudyRecord& study, SearchPlan& plan) {
  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    db::SeriesRecord r = to_record(spec, spec.series[i], static_cast<int>(i));
    r.study_id = study.id;
    store.ensure_series(r);
  }
  std::map<std::string, db::SeriesRecord> by_key;
  for (auto& r : store.series_of_study(study.id)) by_key[r.key] = r;
  for (const auto& s : spec.series) plan.add(s, by_key.at(s.key));
}

// SLURM jobs outlive their orchestrator; another executor would run
// their runs a second time beside them.
void refuse_foreign_slurm_runs(db::Store& store, const StudySpec& spec, const StudyRunOptions& opt,
                               const db::StudyRecord& study) {
  if (opt.executor == "slurm") return;
  for (const auto& run : store.running_runs(study.id))
    if (run.executor_handle.rfind("slurm:", 0) == 0)
      throw StudyChangedError("run " + std::to_string(run.id) + " of study `" + spec.name + "` is SLURM job " +
                              run.executor_handle.substr(6) +
                              ", still queued or running: resume with --executor slurm, or stop the "
                              "study's jobs with `whipple cancel --study " + spec.name + "` first");
}

}  // namespace

std::string runs_root(const std::string& db_path) { return db_path + ".runs"; }

std::string study_runs_root(const StudyRunOptions& opt, const db::StudyRecord& study) {
  return fs::absolute(opt.runs_dir.empty() ? runs_root(opt.db_path) : opt.runs_dir).string() + "/" + study.name +
         "-" + std::to_string(study.id);
}

std::unique_ptr<Executor> executor_for(const StudyRunOptions& opt, const db::StudyRecord& study) {
  SlurmOptions so = opt.slurm;
  so.tag = slurm_job_tag(opt.db_path, study.name, study.id);
  return make_executor(opt.executor, opt.jobs, opt.whipple_binary.empty() ? self_binary() : opt.whipple_binary, so);
}

std::string executor_code_version(const StudyRunOptions& opt) {
  if (opt.executor == "fake") return "fake";
  std::error_code ec;
  if (!opt.whipple_binary.empty() && !fs::equivalent(opt.whipple_binary, self_binary(), ec)) return "";
  return solver::output::version_string();
}

int usable_cores() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

StudyRunOptions with_default_split(StudyRunOptions opt, int runs_at_once, int cores, std::ostream* out) {
  if (opt.jobs > 0 && opt.threads_per_job > 0) return opt;
  if (opt.executor == "slurm") {  // jobs are the cluster's; threads as asked, else 1
    if (opt.threads_per_job == 0) opt.threads_per_job = 1;
    return opt;
  }
  // Runs of different series are independent and scale perfectly, threads
  // within one run less so: one job per series still searching, up to the
  // cores, and the cores left over shared out as threads.
  const int wanted = std::max(1, runs_at_once);
  if (opt.jobs == 0)
    opt.jobs = std::clamp(wanted, 1, std::max(1, cores / std::max(1, opt.threads_per_job)));
  if (opt.threads_per_job == 0) opt.threads_per_job = std::max(1, cores / opt.jobs);
  if (out && !opt.quiet)
    *out << "  " << opt.jobs << " job(s) of " << opt.threads_per_job << " thread(s) on " << cores << " core(s) for "
         << wanted << " series at a time (--jobs and --threads-per-job choose otherwise)\n";
  return opt;
}

int run_study(const StudySpec& spec, const StudyRunOptions& options, std::ostream& out) {
  // No sbatch, or a controller that does not answer: refused before anything is written.
  if (options.executor == "slurm") slurm_preflight();
  db::Store store = db::Store::open(options.db_path, db::OpenMode::ReadWrite);
  DbLock lock(options.db_path, spec.name);
  const db::StudyRecord study = register_study(store, spec, options, out);
  int active = 0;
  for (const auto& s : store.series_of_study(study.id)) active += !s.ended();
  const StudyRunOptions opt = with_default_split(options, active, usable_cores(), &out);
  SearchPlan plan(spec, opt);
  add_series(store, spec, study, plan);
  std::unique_ptr<Executor> exec = executor_for(opt, study);
  refuse_foreign_slurm_runs(store, spec, opt, study);

  DriveSettings ds;
  ds.study_id = study.id;
  ds.root = study_runs_root(opt, study);
  ds.spec_hash = spec.hash;
  ds.max_attempts = spec.max_attempts;
  ds.quiet = opt.quiet;
  ds.reuse = opt.reuse;
  ds.code_version = executor_code_version(opt);
  const auto t_start = std::chrono::steady_clock::now();
  const int status = drive(store, *exec, plan, ds, out);
  exec.reset();
  if (status != 0) return status;
  int exit_code = 0;
  for (std::size_t i = 0; i < plan.items.size(); ++i)
    if (plan.progress(i).state == "failed" || plan.progress(i).state == "inconsistent") exit_code = 1;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (!opt.quiet) out << "study " << spec.name << " finished in " << format_duration(wall) << "\n";
  if (opt.converge) exit_code = std::max(exit_code, converge_study(store, study, {}, opt, out));
  print_status(out, store, study);
  return exit_code;
}

int cancel_study(const std::string& db_path, const std::string& study_name, std::ostream& out) {
  if (!fs::exists(db_path)) throw db::Error("no database " + db_path);
  std::vector<db::StudyRecord> targets;
  {
    db::Store ro = db::Store::open(db_path, db::OpenMode::ReadOnly);
    for (const auto& s : ro.studies())
      if (study_name.empty() || s.name == study_name) targets.push_back(s);
  }
  if (targets.empty()) throw StudyChangedError("no study `" + study_name + "` in " + db_path);

  // A `whipple run` of a target study would take the cancelled jobs for
  // failures and submit them again: stop it first (SIGTERM: it leaves its
  // SLURM jobs, or stops and requeues its local runs), and wait for its lock.
  auto lock = std::make_unique<DbLock>(db_path, std::nothrow);
  if (!lock->held()) {
    const auto [pid, holder] = DbLock::read_holder(db_path + ".lock");
    const bool ours = std::any_of(targets.begin(), targets.end(), [&, h = holder](const auto& s) { return s.name == h; });
    if (ours || holder.empty()) {
      if (pid <= 0) throw StudyBusyError("a `whipple run` holds " + db_path + ".lock and its pid is unknown; stop it first");
      out << "stopping `whipple run` (pid " << pid << ") of study " << (holder.empty() ? "?" : holder) << "\n";
      ::kill(static_cast<pid_t>(pid), SIGTERM);
      bool gone = false;
      for (int i = 0; i < 600 && !gone; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        lock = std::make_unique<DbLock>(db_path, std::nothrow);
        gone = lock->held();
      }
      if (!gone) throw StudyBusyError("`whipple run` (pid " + std::to_string(pid) + ") did not stop within 60 s");
    }
  }

  db::Store store = db::Store::open(db_path, db::OpenMode::ReadWrite);
  int status = 0;
  for (const auto& st : targets) {
    const auto running = store.running_runs(st.id);
    std::vector<db::RunRecord> slurm_runs;
    bool empty_handles = false;
    for (const auto& r : running) {
      if (r.executor_handle.rfind("slurm:", 0) == 0) slurm_runs.push_back(r);
      empty_handles = empty_handles || r.executor_handle.empty();
    }
    if (slurm_runs.empty() && !empty_handles) {
      out << "study " << st.name << ": no SLURM jobs queued or running\n";
      continue;
    }
    // Only jobs not yet ended: an ended job's result is still to be taken in
    // by the next `whipple run`, so its run keeps its row as it is.
    const std::map<std::string, SlurmJob> queue = slurm_queue();
    std::map<std::int64_t, std::string> to_cancel;  // run id → job id
    for (const auto& r : slurm_runs) {
      const std::string id = r.executor_handle.substr(6);
      const SlurmJob* q = slurm_find(queue, id);
      if (q && !slurm_state_final(q->state)) to_cancel[r.id] = id;
    }
    // Runs whose job id never reached the store (the orchestrator died
    // right after sbatch): found by the tag and run id in the job's comment.
    const std::string tag = slurm_job_tag(db_path, st.name, st.id);
    for (const auto& j : slurm_jobs_of(queue, tag))
      for (const auto& r : running)
        if (r.id == j.run_id && r.attempts == j.attempt && r.executor_handle.empty() &&
            !slurm_state_final(j.job.state))
          to_cancel[r.id] = j.job.id;
    std::vector<std::string> ids;
    for (const auto& [run, id] : to_cancel) ids.push_back(id);
    slurm_cancel(ids);  // throws, with the store untouched, when scancel fails
    {
      db::Transaction t(store);
      for (const auto& [run, id] : to_cancel) store.requeue_run(run);
      t.commit();
    }
    out << "study " << st.name << ": cancelled " << ids.size() << " SLURM job(s)";
    for (std::size_t k = 0; k < ids.size() && k < 50; ++k) out << (k ? " " : ": ") << ids[k];
    if (ids.size() > 50) out << " …";
    out << "; their runs are queued again (`whipple run` resumes the study)\n";
  }
  return status;
}

}  // namespace whipple::study
