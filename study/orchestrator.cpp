#include "study/orchestrator.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <new>
#include <ostream>
#include <set>
#include <thread>

#include "db/store.h"
#include "solver/output/run_summary.h"
#include "study/planner.h"
#include "study/progress.h"

namespace whipple::study {

namespace fs = std::filesystem;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_stop_signal(int) { g_stop = 1; }

// Installs SIGINT/SIGTERM handlers for the life of a study run.
class SignalGuard {
 public:
  SignalGuard() {
    g_stop = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

// One orchestrator per database: an advisory lock the kernel drops when the
// process dies, however it dies (SIGKILL, power cut), so a stale lock never
// blocks a resume.
// The lock file holds "PID STUDY" of its holder, for the message below and
// for `whipple cancel`, which stops the holder of the study it cancels.
class DbLock {
 public:
  explicit DbLock(const std::string& db_path, const std::string& study = "") : path_(db_path + ".lock") {
    if (!try_lock()) {
      const auto [pid, holder] = read_holder(path_);
      ::close(fd_);
      fd_ = -1;
      throw StudyBusyError("another `whipple run` (pid " + (pid > 0 ? std::to_string(pid) : std::string("?")) +
                           ") is running a study in " + db_path + "; wait for it or stop it first");
    }
    write_holder(study);
  }
  // Not throwing: for `whipple cancel`, which waits for the holder to go.
  DbLock(const std::string& db_path, std::nothrow_t) : path_(db_path + ".lock") {
    if (!try_lock() && fd_ >= 0) {
      ::close(fd_);
      fd_ = -1;
    }
  }
  bool held() const { return fd_ >= 0; }
  void write_holder(const std::string& study) {
    const std::string text = std::to_string(getpid()) + " " + study;
    if (ftruncate(fd_, 0) == 0 && pwrite(fd_, text.data(), text.size(), 0) < 0) {
      // The holder is only for messages and `whipple cancel`.
    }
  }
  static std::pair<long, std::string> read_holder(const std::string& path) {
    char buf[512] = {0};
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return {0, ""};
    const ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
    ::close(fd);
    if (n <= 0) return {0, ""};
    std::string t(buf, static_cast<std::size_t>(n));
    const auto sp = t.find(' ');
    return {std::atol(t.substr(0, sp).c_str()), sp == std::string::npos ? "" : t.substr(sp + 1)};
  }
  ~DbLock() {
    if (fd_ >= 0) ::close(fd_);  // releases the lock
  }

 private:
  bool try_lock() {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw StudyBusyError("cannot open the lock file " + path_);
    return flock(fd_, LOCK_EX | LOCK_NB) == 0;
  }
  std::string path_;
  int fd_ = -1;
};

std::string self_binary() {
  std::error_code ec;
  const auto p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("whipple") : p.string();
}

struct Item {
  const SeriesSpec* spec = nullptr;
  db::SeriesRecord rec;
  SeriesProgress progress;
  std::vector<db::RunRecord> runs;  // as last read
  bool dirty = true;
};

struct InFlight {
  std::size_t item;
  double value;
  int attempt;
  std::string handle;
};

// A run's directory, named by its series and its value so that it can be
// made before the run's row exists and read without the database.
std::string run_dir_for(const std::string& root, const Item& it, double value) {
  char b[96];
  std::snprintf(b, sizeof b, "/series-%04lld/%s-%.17g", static_cast<long long>(it.rec.id),
                it.rec.variable.c_str(), value);
  return root + b;
}

// Runs the remaining search would still take, for the ETA.
int remaining_runs(const Item& it) {
  const auto& p = it.progress;
  if (p.terminal()) return 0;
  if (it.rec.kind == "sweep") return static_cast<int>(sweep_values(it.rec).size()) - p.completed;
  const SearchSettings s = search_settings(it.rec);
  double width = std::abs(s.hi - s.lo);
  int n = 0;
  if (p.safe && p.fail) width = std::abs(*p.fail - *p.safe);
  else n = static_cast<int>(p.next.size());
  for (; width > s.tolerance; width *= 0.5) ++n;
  return n;
}

std::string bracket_text(const Item& it) {
  const auto v = series_variable(it.rec);
  if (!v) return "";
  const auto& p = it.progress;
  if (it.rec.kind == "sweep")
    return std::to_string(p.completed) + "/" + std::to_string(sweep_values(it.rec).size()) + " values";
  auto f = [&](const std::optional<double>& x) { return x ? format_value(*v, *x) : std::string("?"); };
  return std::string(variable_info(*v).name) + " safe " + f(p.safe) + ", fails " + f(p.fail);
}

}  // namespace

std::string runs_root(const std::string& db_path) { return db_path + ".runs"; }

int run_study(const StudySpec& spec, const StudyRunOptions& opt, std::ostream& out) {
  // No sbatch, or a controller that does not answer: refused before anything is written.
  if (opt.executor == "slurm") slurm_preflight();
  db::Store store = db::Store::open(opt.db_path, db::OpenMode::ReadWrite);
  DbLock lock(opt.db_path, spec.name);

  // The study: refuse a changed file under the same name, unless asked for a new study.
  std::optional<db::StudyRecord> study = store.find_study(spec.name);
  if (study && study->spec_hash != spec.hash) {
    if (!opt.new_study)
      throw StudyChangedError(
          "study `" + spec.name + "` in " + opt.db_path + " was run from a different study file (" +
          study->spec_path + ", hash " + study->spec_hash.substr(0, 12) + "; this file " +
          spec.hash.substr(0, 12) +
          "). Rename the study, or pass --new to archive the stored one and start afresh.");
  }
  if (study && opt.new_study && study->spec_hash != spec.hash) {
    store.archive_study(study->id);
    study.reset();
  }
  if (!study) {
    db::StudyRecord r;
    r.name = spec.name;
    r.spec_hash = spec.hash;
    r.spec_path = spec.file;
    r.spec_text = spec.text;
    r.code_version = solver::output::version_string();
    r.id = store.create_study(r);
    study = store.find_study(spec.name);
    if (!opt.quiet) out << "study " << spec.name << ": new, " << spec.series.size() << " series\n";
  } else if (!opt.quiet) {
    out << "study " << spec.name << ": resuming from " << opt.db_path << "\n";
  }
  const std::string root = fs::absolute(opt.runs_dir.empty() ? runs_root(opt.db_path) : opt.runs_dir).string() +
                           "/" + spec.name + "-" + std::to_string(study->id);

  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    db::SeriesRecord r = to_record(spec, spec.series[i], static_cast<int>(i));
    r.study_id = study->id;
    store.ensure_series(r);
  }
  std::vector<Item> items;
  {
    std::map<std::string, db::SeriesRecord> by_key;
    for (auto& r : store.series_of_study(study->id)) by_key[r.key] = r;
    for (const auto& s : spec.series) items.push_back({&s, by_key.at(s.key), {}, {}, true});
  }

  const std::string binary = opt.whipple_binary.empty() ? self_binary() : opt.whipple_binary;
  std::unique_ptr<Executor> exec;
  if (opt.executor == "fake") {
    exec = make_fake_executor(opt.jobs);
  } else if (opt.executor == "slurm") {
    SlurmOptions so = opt.slurm;
    so.tag = slurm_job_tag(opt.db_path, spec.name, study->id);
    exec = make_slurm_executor(so, binary);
  } else {
    exec = make_local_executor(opt.jobs, binary);
  }
  // SLURM jobs outlive their orchestrator; another executor would run
  // their runs a second time beside them.
  if (opt.executor != "slurm")
    for (const auto& run : store.running_runs(study->id))
      if (run.executor_handle.rfind("slurm:", 0) == 0)
        throw StudyChangedError("run " + std::to_string(run.id) + " of study `" + spec.name + "` is SLURM job " +
                                run.executor_handle.substr(6) +
                                ", still queued or running: resume with --executor slurm, or stop the "
                                "study's jobs with `whipple cancel --study " + spec.name + "` first");
  auto request_for = [&](const Item& it, const db::RunRecord& run) {
    RunRequest q;
    q.run_id = run.id;
    q.attempt = run.attempts;
    q.run_dir = run.run_dir;
    q.scenario = spec.scenario;
    q.overrides = run_overrides(*it.spec, run.value);
    q.threads = opt.threads_per_job;
    q.time_limit_s = spec.run_time_limit_s;
    return q;
  };

  std::map<std::int64_t, InFlight> inflight;
  std::map<std::int64_t, std::size_t> series_index;
  for (std::size_t i = 0; i < items.size(); ++i) series_index[items[i].rec.id] = i;

  // Runs a dead orchestrator left "running": adopt them or run them again.
  {
    int requeued = 0, adopted = 0;
    for (const auto& run : store.running_runs(study->id)) {
      const auto si = series_index.find(run.series_id);
      if (si != series_index.end() && exec->adopt(request_for(items[si->second], run), run.executor_handle)) {
        inflight[run.id] = {si->second, run.value, run.attempts, run.executor_handle};
        ++adopted;
      } else {
        store.requeue_run(run.id);
        ++requeued;
      }
    }
    if (!opt.quiet && (requeued || adopted))
      out << "  " << requeued << " run(s) left running by a stopped orchestrator will run again"
          << (adopted ? ", " + std::to_string(adopted) + " adopted" : std::string()) << "\n";
  }

  SignalGuard signals;
  const auto t_start = std::chrono::steady_clock::now();
  double session_run_seconds = 0;
  int session_runs = 0;
  int total_completed = 0, total_failed = 0;
  for (const auto& run : store.runs_of_study(study->id)) {
    if (run.state == "completed") {
      ++total_completed;
      if (run.wall_seconds) {
        session_run_seconds += *run.wall_seconds;
        ++session_runs;
      }
    }
    if (run.state == "failed") ++total_failed;
  }

  auto print_progress = [&](const std::string& event) {
    if (opt.quiet) return;
    int done = 0, remaining = 0;
    for (const auto& it : items) {
      done += it.progress.terminal();
      remaining += remaining_runs(it);
    }
    const double mean = session_runs ? session_run_seconds / session_runs : NAN;
    const int lanes = std::max(1, exec->slots());
    const double eta = std::isnan(mean) ? NAN : mean * std::ceil(double(remaining) / lanes);
    char head[160];
    std::snprintf(head, sizeof head, "[series %zu/%zu done | runs %d done, %zu running, %d failed | ETA %s] ",
                  static_cast<std::size_t>(done), items.size(), total_completed, inflight.size(),
                  total_failed, std::isnan(eta) ? "?" : format_duration(eta).c_str());
    out << head << event << "\n" << std::flush;
  };

  // Reads a series' runs, derives its state and writes it back when it
  // changed; returns the event to print (or nothing).
  auto refresh = [&](Item& it) -> std::string {
    it.dirty = false;
    it.runs = store.runs_of_series(it.rec.id);
    SeriesProgress p = derive_progress(it.rec, it.runs);
    const bool changed = p.state != it.rec.state || p.safe != it.rec.bracket_safe ||
                         p.fail != it.rec.bracket_fail || p.e_max_b.value != it.rec.e_max_b ||
                         p.e_max_b.half_gap != it.rec.e_max_b_uncertainty ||
                         p.e_max_b.overlap != it.rec.e_max_overlap || p.i_max_b.value != it.rec.i_max_b ||
                         p.i_max_b.half_gap != it.rec.i_max_b_uncertainty ||
                         p.i_max_b.overlap != it.rec.i_max_overlap ||
                         p.threshold != it.rec.threshold || p.message != it.rec.message;
    it.progress = p;
    // Pending rows no longer needed (none in a plain search; kept honest).
    if (p.terminal())
      for (const auto& r : it.runs)
        if (r.state == "pending") store.cancel_run(r.id);
    if (!changed) return "";
    apply_progress(it.rec, p);
    store.write_series_result(it.rec);
    std::string ev = it.rec.key + ": " + p.state;
    const std::string b = bracket_text(it);
    if (!b.empty()) ev += " (" + b + ")";
    if (p.threshold) {
      const auto v = series_variable(it.rec);
      ev += ", threshold " + format_value(*v, *p.threshold) + " ± " +
            format_value(*v, *p.threshold_uncertainty);
    }
    if (!p.message.empty()) ev += ": " + p.message;
    return ev;
  };

  int exit_code = 0;
  for (;;) {
    if (g_stop) {
      if (exec->durable_handles()) {
        // Cluster jobs go on without the orchestrator; the next run adopts them.
        if (!opt.quiet)
          out << "interrupted: " << inflight.size() << " " << exec->name()
              << " job(s) left queued or running; run the same command to follow them, or "
                 "`whipple cancel` to stop them\n";
        return 130;
      }
      exec->cancel_all();
      for (const auto& [id, f] : inflight) store.requeue_run(id);
      if (!opt.quiet)
        out << "interrupted: " << inflight.size()
            << " run(s) stopped and queued again; run the same command to resume\n";
      return 130;
    }
    // Derive each changed series from its stored runs; write its state back.
    for (auto& it : items) {
      if (!it.dirty) continue;
      db::Transaction t(store);
      const std::string ev = refresh(it);
      t.commit();
      if (!ev.empty()) print_progress(ev);
    }
    // Dispatch what the searches need, while there are free slots: all of
    // this pass's runs at once (one job array on a cluster).
    std::vector<RunRequest> batch;
    std::vector<InFlight> batch_info;
    auto free_slots = [&] { return exec->in_flight() + static_cast<int>(batch.size()) < exec->slots(); };
    for (std::size_t i = 0; i < items.size() && free_slots(); ++i) {
      Item& it = items[i];
      if (it.progress.terminal()) continue;
      for (double v : it.progress.next) {
        if (!free_slots()) break;
        const bool busy = std::any_of(inflight.begin(), inflight.end(), [&](const auto& kv) {
          return kv.second.item == i && kv.second.value == v;
        });
        if (busy) continue;
        // Recorded as running before it starts: if this process dies in
        // between, the resume finds it "running", and runs it again (or,
        // on a cluster, finds its job by the run id in the job's comment).
        db::RunRecord probe;
        probe.value = v;
        probe.run_dir = run_dir_for(root, it, v);
        for (const auto& r : it.runs)
          if (r.value == v) probe = r;
        RunRequest q = request_for(it, probe);
        const db::RunRecord run = store.start_run(it.rec.id, v, probe.run_dir, this_host(), "",
                                                  db::utc_now_iso8601(), spec.hash, exec->describe(q));
        if (run.state != "running") continue;  // completed or failed meanwhile: derive sees it
        batch.push_back(request_for(it, run));
        batch_info.push_back({i, v, run.attempts, ""});
      }
    }
    if (!batch.empty()) {
      std::vector<std::string> handles;
      try {
        handles = exec->submit_many(batch);
      } catch (const std::exception& e) {
        // Not submitted: back in the queue, as if never dispatched. Jobs
        // submitted before keep running; the next run follows them.
        for (const auto& q : batch) store.requeue_run(q.run_id);
        throw ExecutorError(std::string(e.what()) + " (" + std::to_string(batch.size()) +
                            " run(s) put back in the queue; " + std::to_string(inflight.size()) +
                            " earlier one(s) left running)");
      }
      if (exec->durable_handles()) {
        db::Transaction t(store);
        for (std::size_t k = 0; k < batch.size(); ++k) store.set_handle(batch[k].run_id, handles[k]);
        t.commit();
      }
      for (std::size_t k = 0; k < batch.size(); ++k) {
        batch_info[k].handle = handles[k];
        inflight[batch[k].run_id] = batch_info[k];
      }
    }
    bool all_terminal = true;
    for (const auto& it : items) all_terminal = all_terminal && it.progress.terminal();
    if (all_terminal && inflight.empty()) break;
    if (inflight.empty()) {
      // Every changed series was derived and every needed value dispatched:
      // nothing running here means a series wants a value it cannot get.
      out << "error: no series can make progress:";
      for (const auto& it : items)
        if (!it.progress.terminal()) out << " " << it.rec.key << " (" << it.progress.state << ")";
      out << "\n";
      return 1;
    }

    for (auto& c : exec->wait(0.5)) {
      const auto f = inflight.find(c.run_id);
      if (f == inflight.end()) continue;
      Item& it = items[f->second.item];
      // The run's end and its series' new state in one commit.
      db::Transaction t(store);
      if (c.end.executor_handle.empty()) c.end.executor_handle = f->second.handle;
      store.finish_run(c.run_id, c.end, spec.max_attempts);
      const std::string series_event = refresh(it);
      t.commit();
      const auto v = series_variable(it.rec);
      std::string ev = "run " + std::to_string(c.run_id) + " " + it.rec.key + " at " +
                       format_value(*v, f->second.value) + ": ";
      if (c.end.completed) {
        ++total_completed;
        if (c.end.wall_seconds) {
          session_run_seconds += *c.end.wall_seconds;
          ++session_runs;
        }
        ev += c.end.outcome.empty() ? "completed" : c.end.outcome;
        if (c.end.e_max) {
          char b[64];
          std::snprintf(b, sizeof b, ", E_max %.4g MJ/m^2", *c.end.e_max * 1e-6);
          ev += b;
        }
        if (c.end.wall_seconds) ev += " [" + format_duration(*c.end.wall_seconds) + "]";
      } else {
        const int attempt = f->second.attempt + 1;
        const bool last = attempt >= spec.max_attempts;
        if (last) ++total_failed;
        ev += "FAILED (attempt " + std::to_string(attempt) + " of " + std::to_string(spec.max_attempts) +
              (last ? "" : ", will retry") + "): " + c.end.message;
      }
      inflight.erase(f);
      print_progress(ev);
      if (!series_event.empty()) print_progress(series_event);
    }
  }

  for (const auto& it : items)
    if (it.progress.state == "failed" || it.progress.state == "inconsistent") exit_code = 1;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (!opt.quiet) out << "study " << spec.name << " finished in " << format_duration(wall) << "\n";
  print_status(out, store, *study);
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
