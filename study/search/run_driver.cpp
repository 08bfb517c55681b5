#include "study/search/run_driver.h"

#include <signal.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <ostream>
#include <set>

#include "study/input/scenario_io.h"
#include "study/input/units.h"
#include "study/search/planner.h"

namespace whipple::study {

namespace fs = std::filesystem;

std::string self_binary() {
  std::error_code ec;
  const auto p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "whipple";
  // Rebuilt or upgraded while a study runs: the kernel then names this
  // process's image "<path> (deleted)"; the runs still to start use the file
  // now at <path>.
  std::string path = p.string();
  const std::string deleted = " (deleted)";
  if (path.size() > deleted.size() && path.compare(path.size() - deleted.size(), deleted.size(), deleted) == 0) {
    const std::string now = path.substr(0, path.size() - deleted.size());
    if (fs::exists(now, ec)) path = now;
  }
  return path;
}

bool identifies_code(const std::string& version) {
  return !version.empty() && version.find("-dirty") == std::string::npos &&
         version.find("unknown") == std::string::npos;
}

std::optional<db::RunRecord> find_reusable(db::Store& store, const std::string& fingerprint,
                                           const std::string& reuse, const std::string& code_version,
                                           std::int64_t self) {
  if (fingerprint.empty() || reuse == "off") return std::nullopt;
  if (reuse == "same-version" && !identifies_code(code_version)) return std::nullopt;
  const std::string version = reuse == "same-version" ? code_version : "";
  for (const auto& r : store.completed_runs_with_fingerprint(fingerprint, version)) {
    std::error_code ec;
    if (r.id != self && !r.result_path.empty() && fs::exists(r.result_path, ec)) return r;
  }
  return std::nullopt;
}

std::string input_fingerprint(const RunRequest& r) {
  try {
    return scenario_fingerprint(load_scenario(r.scenario, r.overrides));
  } catch (const std::exception&) {
    return "";
  }
}

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_stop_signal(int) { g_stop = 1; }

// Installs SIGINT/SIGTERM handlers for the life of a drive.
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

struct InFlight {
  std::size_t item;
  double value;
  int attempt;
  std::string handle;
};

// A run's directory, named by its series, its preset (for a check run) and
// its value in SI, so that it can be made before the run's row exists and
// read without the database. The value is written in the shortest form that
// reads back to the same double ("scale-0.1", not "scale-0.10000000000000001");
// a run that already has a row keeps the directory recorded in it.
std::string run_dir_for(const std::string& root, const DriveItem& it, double value) {
  char b[96];
  std::snprintf(b, sizeof b, "/series-%04lld", static_cast<long long>(it.rec.id));
  std::string dir = root + b;
  if (!it.check_resolution.empty()) dir += "/check-" + it.check_resolution;
  char v[64];
  const auto end = std::to_chars(v, v + sizeof v, value).ptr;
  return dir + "/" + it.rec.variable + "-" + std::string(v, end);
}

std::string value_text(const db::SeriesRecord& rec, double value) {
  return format_value(variable_of(rec), value);
}

class Driver {
 public:
  Driver(db::Store& store, Executor& exec, DrivePlan& plan, const DriveSettings& s, std::ostream& out)
      : store_(store), exec_(exec), plan_(plan), s_(s), out_(out) {}

  int run() {
    adopt_left_running();
    count_stored_runs();
    SignalGuard signals;
    for (;;) {
      if (g_stop) return stop();
      derive_changed();
      if (dispatch()) continue;  // results reused: derive again before waiting
      if (all_terminal() && inflight_.empty()) return 0;
      if (inflight_.empty()) return stuck();
      for (auto& c : exec_.wait(0.5)) take_in(c);
    }
  }

 private:
  std::size_t find_item(const db::RunRecord& run) const {
    for (std::size_t i = 0; i < plan_.items.size(); ++i)
      if (plan_.items[i].rec.id == run.series_id && plan_.items[i].check_resolution == run.check_resolution)
        return i;
    return plan_.items.size();
  }

  // Runs a dead process left "running": adopted (a cluster job) or run again.
  void adopt_left_running() {
    int requeued = 0, adopted = 0;
    for (const auto& run : store_.running_runs(s_.study_id, s_.kind)) {
      const std::size_t i = find_item(run);
      if (i < plan_.items.size() && exec_.adopt(plan_.request(i, run), run.executor_handle)) {
        inflight_[run.id] = {i, run.value, run.attempts, run.executor_handle};
        ++adopted;
      } else if (i < plan_.items.size()) {
        store_.requeue_run(run.id);
        ++requeued;
      }
    }
    if (!s_.quiet && (requeued || adopted))
      out_ << "  " << requeued << " run(s) left running by a stopped orchestrator will run again"
           << (adopted ? ", " + std::to_string(adopted) + " adopted" : std::string()) << "\n";
  }

  void count_stored_runs() {
    for (const auto& run : store_.runs_of_study(s_.study_id, s_.kind)) {
      if (find_item(run) == plan_.items.size()) continue;
      if (run.state == "completed") count_completed(run.wall_seconds);
      if (run.state == "failed") ++failed_;
    }
  }
  void count_completed(const std::optional<double>& wall) {
    ++completed_;
    if (!wall) return;
    run_seconds_ += *wall;
    ++timed_runs_;
  }

  void print_progress(const std::string& event) {
    if (s_.quiet) return;
    int done = 0, remaining = 0;
    for (std::size_t i = 0; i < plan_.items.size(); ++i) {
      done += plan_.items[i].terminal;
      remaining += plan_.remaining(i);
    }
    const double mean = timed_runs_ ? run_seconds_ / timed_runs_ : NAN;
    const int lanes = std::max(1, exec_.slots());
    const double eta = std::isnan(mean) ? NAN : mean * std::ceil(double(remaining) / lanes);
    char head[224];
    const std::string reused = reused_ ? " (" + std::to_string(reused_) + " reused)" : std::string();
    std::snprintf(head, sizeof head, "[%s %d/%zu done | runs %d done%s, %zu running, %d failed | ETA %s] ",
                  s_.noun.c_str(), done, plan_.items.size(), completed_, reused.c_str(), inflight_.size(), failed_,
                  std::isnan(eta) ? "?" : format_duration(eta).c_str());
    out_ << head << event << "\n" << std::flush;
  }

  void derive_changed() {
    for (std::size_t i = 0; i < plan_.items.size(); ++i) {
      if (!plan_.items[i].dirty) continue;
      db::Transaction t(store_);
      plan_.items[i].dirty = false;
      const std::string ev = plan_.refresh(store_, i);
      t.commit();
      if (!ev.empty()) print_progress(ev);
    }
  }

  bool in_flight(std::size_t i, double v) const {
    return std::any_of(inflight_.begin(), inflight_.end(),
                       [&](const auto& kv) { return kv.second.item == i && kv.second.value == v; });
  }

  // A completed run with these inputs, and this code version unless any
  // version will do, whose result file is still there; or none.
  std::optional<db::RunRecord> reusable(const std::string& fingerprint, std::int64_t self) {
    return find_reusable(store_, fingerprint, s_.reuse, s_.code_version, self);
  }

  // The fingerprint of item i's run at v, computed once per drive: it
  // depends on the scenario and the run's options only, which do not change.
  const std::string& fingerprint_of(std::size_t i, double v) {
    const auto key = std::make_pair(i, v);
    auto f = fingerprints_.find(key);
    if (f == fingerprints_.end()) {
      db::RunRecord probe;
      probe.value = v;
      f = fingerprints_.emplace(key, input_fingerprint(plan_.request(i, probe))).first;
    }
    return f->second;
  }

  // Whether item i's run at v would take an earlier result now (the store is
  // asked each time: a run of this drive may have just computed it).
  bool would_reuse(std::size_t i, double v) {
    return s_.reuse != "off" && reusable(fingerprint_of(i, v), -1).has_value();
  }

  // Recorded as running before it starts: if this process dies in between,
  // the next drive finds it "running" and runs it again (or, on a cluster,
  // finds its job by the run id in the job's comment). A run whose inputs
  // were computed before is completed at once with that result; returns
  // true for such a run.
  bool start(std::size_t i, double v) {
    DriveItem& it = plan_.items[i];
    db::RunRecord probe;
    probe.value = v;
    probe.run_dir = run_dir_for(s_.root, it, v);
    for (const auto& r : it.runs)
      if (r.value == v) probe = r;
    db::Transaction t(store_);
    const db::RunRecord run =
        store_.start_run(it.rec.id, v, probe.run_dir, this_host(), "", db::utc_now_iso8601(), s_.spec_hash,
                         exec_.describe(plan_.request(i, probe)), it.check_resolution);
    if (run.state != "running") return false;  // completed or failed meanwhile: refresh sees it
    RunRequest request = plan_.request(i, run);
    const std::string fingerprint = fingerprint_of(i, v);
    if (!fingerprint.empty()) store_.set_fingerprint(run.id, fingerprint);
    if (const auto source = reusable(fingerprint, run.id)) {
      const std::int64_t origin = store_.finish_as_reused(run.id, *source);
      it.dirty = true;
      t.commit();
      count_completed(std::nullopt);
      ++reused_;
      print_progress("run " + std::to_string(run.id) + " " + it.label + " at " + value_text(it.rec, v) + ": " +
                     (source->outcome.empty() ? std::string("completed") : source->outcome) +
                     ", reused the result of run " + std::to_string(origin));
      return true;
    }
    t.commit();
    batch_.push_back(std::move(request));
    batch_info_.push_back({i, v, run.attempts, ""});
    return false;
  }

  bool free_slot() const { return exec_.in_flight() + static_cast<int>(batch_.size()) < exec_.slots(); }

  // What the items want, while there are free slots: all of this pass's
  // runs at once. A run that takes an earlier result needs no slot, so those
  // are started even when every slot is taken: a series whose runs were all
  // computed before does not wait behind another series' long runs. True
  // when a run took an earlier result (its item then wants new values).
  bool dispatch() {
    batch_.clear();
    batch_info_.clear();
    bool reused = false;
    for (std::size_t i = 0; i < plan_.items.size(); ++i) {
      if (plan_.items[i].terminal) continue;
      for (double v : plan_.items[i].wanted) {
        if (in_flight(i, v)) continue;
        if (free_slot() || would_reuse(i, v)) reused |= start(i, v);
      }
    }
    if (!batch_.empty()) submit();
    return reused;
  }

  void submit() {
    std::vector<std::string> handles;
    try {
      handles = exec_.submit_many(batch_);
    } catch (const std::exception& e) {
      // Not submitted: back in the queue, as if never dispatched. Jobs
      // submitted before keep running; the next drive follows them.
      for (const auto& q : batch_) store_.requeue_run(q.run_id);
      throw ExecutorError(std::string(e.what()) + " (" + std::to_string(batch_.size()) +
                          " run(s) put back in the queue; " + std::to_string(inflight_.size()) +
                          " earlier one(s) left running)");
    }
    if (exec_.durable_handles()) {
      db::Transaction t(store_);
      for (std::size_t k = 0; k < batch_.size(); ++k) store_.set_handle(batch_[k].run_id, handles[k]);
      t.commit();
    }
    for (std::size_t k = 0; k < batch_.size(); ++k) {
      batch_info_[k].handle = handles[k];
      inflight_[batch_[k].run_id] = batch_info_[k];
    }
  }

  bool all_terminal() const {
    return std::all_of(plan_.items.begin(), plan_.items.end(), [](const DriveItem& it) { return it.terminal; });
  }

  // Every changed item was derived and every wanted value dispatched:
  // nothing running means an item wants a value it cannot get.
  int stuck() {
    out_ << "error: no " << s_.noun << " can make progress:";
    for (const auto& it : plan_.items)
      if (!it.terminal) out_ << " " << it.label << " (" << it.state << ")";
    out_ << "\n";
    return 1;
  }

  int stop() {
    if (exec_.durable_handles()) {
      // Cluster jobs go on without this process; the next drive adopts them.
      if (!s_.quiet)
        out_ << "interrupted: " << inflight_.size() << " " << exec_.name()
             << " job(s) left queued or running; run the same command to follow them, or "
                "`whipple cancel` to stop them\n";
      return 130;
    }
    exec_.cancel_all();
    for (const auto& [id, f] : inflight_) store_.requeue_run(id);
    if (!s_.quiet)
      out_ << "interrupted: " << inflight_.size() << " run(s) stopped and queued again; run the same command to resume\n";
    return 130;
  }

  std::string completed_text(const db::RunEnd& e) const {
    std::string ev = e.outcome.empty() ? "completed" : e.outcome;
    char b[64];
    if (e.e_max) {
      std::snprintf(b, sizeof b, ", E_max %.4g MJ/m^2", *e.e_max * 1e-6);
      ev += b;
    }
    if (e.i_max) {
      std::snprintf(b, sizeof b, ", I_max %.4g kN s/m^2", *e.i_max * 1e-3);
      ev += b;
    }
    if (e.wall_seconds) ev += " [" + format_duration(*e.wall_seconds) + "]";
    return ev;
  }

  std::string failed_text(const db::RunEnd& e, const InFlight& f) {
    const int attempt = f.attempt + 1;
    const bool last = attempt >= s_.max_attempts;
    if (last) ++failed_;
    return "FAILED (attempt " + std::to_string(attempt) + " of " + std::to_string(s_.max_attempts) +
           (last ? "" : ", will retry") + "): " + e.message;
  }

  // The run's end and its item's new state in one commit.
  void take_in(RunCompletion& c) {
    const auto f = inflight_.find(c.run_id);
    if (f == inflight_.end()) return;
    DriveItem& it = plan_.items[f->second.item];
    db::Transaction t(store_);
    if (c.end.executor_handle.empty()) c.end.executor_handle = f->second.handle;
    store_.finish_run(c.run_id, c.end, s_.max_attempts);
    it.dirty = false;
    const std::string item_event = plan_.refresh(store_, f->second.item);
    t.commit();
    std::string ev = "run " + std::to_string(c.run_id) + " " + it.label + " at " + value_text(it.rec, f->second.value) + ": ";
    if (c.end.completed) {
      count_completed(c.end.wall_seconds);
      ev += completed_text(c.end);
    } else {
      ev += failed_text(c.end, f->second);
    }
    inflight_.erase(f);
    print_progress(ev);
    if (!item_event.empty()) print_progress(item_event);
  }

  db::Store& store_;
  Executor& exec_;
  DrivePlan& plan_;
  const DriveSettings& s_;
  std::ostream& out_;
  std::map<std::int64_t, InFlight> inflight_;
  std::vector<RunRequest> batch_;
  std::map<std::pair<std::size_t, double>, std::string> fingerprints_;  // fingerprint_of's
  std::vector<InFlight> batch_info_;
  int completed_ = 0, failed_ = 0, timed_runs_ = 0, reused_ = 0;
  double run_seconds_ = 0;
};

}  // namespace

int drive(db::Store& store, Executor& exec, DrivePlan& plan, const DriveSettings& s, std::ostream& out) {
  return Driver(store, exec, plan, s, out).run();
}

}  // namespace whipple::study
