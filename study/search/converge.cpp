#include "study/search/converge.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <ostream>
#include <set>

#include "db/limits.h"
#include "study/input/units.h"
#include "study/search/db_lock.h"
#include "study/search/planner.h"
#include "study/search/run_driver.h"

namespace whipple::study {

namespace fs = std::filesystem;

namespace {

// "; both fail at default: its limit there lies below 6.0625 km/s", or "".
std::string shift_note(const db::SeriesRecord& rec, const db::ResolutionCheck& c) {
  const StudyVariable v = variable_of(rec);
  const std::string t = db::shift_text(rec, c, [&](double x) { return format_value(v, x); });
  return t.empty() ? "" : "; " + t;
}

// One item per series: its check runs at the next finer preset.
class CheckPlan final : public DrivePlan {
 public:
  CheckPlan(const StudyRunOptions& opt, const RunLimits& limits) : opt_(opt), limits_(limits) {}

  // False when the series' stored inputs cannot be read (nothing to rerun).
  bool add(const db::SeriesRecord& rec, const std::string& preset) {
    StoredInputs in = stored_inputs(rec);
    if (in.scenario.empty()) return false;
    in.spec.resolution = preset;
    inputs_.push_back(std::move(in));
    checks_.emplace_back();
    DriveItem it;
    it.rec = rec;
    it.check_resolution = preset;
    it.label = rec.key + " (check at " + preset + ")";
    it.state = db::to_string(db::CheckState::NotChecked);
    items.push_back(std::move(it));
    return true;
  }
  const db::ResolutionCheck& check(std::size_t i) const { return checks_[i]; }

  std::string refresh(db::Store& store, std::size_t i) override {
    DriveItem& it = items[i];
    it.runs.clear();
    for (auto& r : store.runs_of_series(it.rec.id, db::RunKind::Check))
      if (r.check_resolution == it.check_resolution) it.runs.push_back(std::move(r));
    const db::CheckState before = checks_[i].state;
    checks_[i] = db::derive_check(it.rec, store.runs_of_series(it.rec.id), it.runs);
    const db::ResolutionCheck& c = checks_[i];
    it.state = db::to_string(c.state);
    it.terminal = c.state != db::CheckState::NotChecked && c.state != db::CheckState::Incomplete;
    it.wanted.clear();
    if (it.terminal) return c.state == before ? "" : event(i);
    auto open = [](const std::optional<db::RunRecord>& r) {
      return !r || (r->state != "completed" && r->state != "failed");
    };
    if (open(c.safe_check)) it.wanted.push_back(*c.safe_value);
    if (open(c.fail_check)) it.wanted.push_back(*c.fail_value);
    return "";
  }

  RunRequest request(std::size_t i, const db::RunRecord& run) const override {
    RunRequest q;
    q.run_id = run.id;
    q.attempt = run.attempts;
    q.run_dir = run.run_dir;
    q.scenario = inputs_[i].scenario;
    q.overrides = run_overrides(inputs_[i].spec, run.value);
    q.threads = opt_.threads_per_job;
    q.time_limit_s = limits_.run_time_limit_s;
    q.checkpoint_every_s = limits_.checkpoint_every_s;
    return q;
  }

  int remaining(std::size_t i) const override { return items[i].terminal ? 0 : static_cast<int>(items[i].wanted.size()); }

 private:
  std::string event(std::size_t i) const {
    const db::ResolutionCheck& c = checks_[i];
    return items[i].rec.key + ": resolution check " + check_text(c) + (c.message.empty() ? "" : ": " + c.message) +
           shift_note(items[i].rec, c);
  }

  const StudyRunOptions& opt_;
  RunLimits limits_;
  std::vector<StoredInputs> inputs_;
  std::vector<db::ResolutionCheck> checks_;
};

bool wanted(const std::vector<std::int64_t>& ids, std::int64_t id) {
  return ids.empty() || std::find(ids.begin(), ids.end(), id) != ids.end();
}

// Why a series gets no check, or "" when it can have one.
std::string why_not_checkable(const db::SeriesRecord& s, const db::ResolutionCheck& c) {
  if (c.state == db::CheckState::AtFinest)
    return "already at the finest preset (fine): cannot be checked for resolution";
  if (c.state != db::CheckState::NotApplicable) return "";
  if (s.kind != "threshold") return "a sweep has no threshold to check";
  return "not converged (" + s.state + "): no bracket to check";
}

// The series to check, each with its finer preset; says why others are left.
void select(db::Store& store, const db::StudyRecord& study, const std::vector<std::int64_t>& ids, CheckPlan& plan,
            std::ostream& out) {
  int skipped = 0;
  for (const auto& s : store.series_of_study(study.id)) {
    if (!wanted(ids, s.id)) continue;
    const auto c = db::derive_check(s, store.runs_of_series(s.id), store.runs_of_series(s.id, db::RunKind::Check));
    const std::string why = why_not_checkable(s, c);
    if (why.empty()) {
      if (!plan.add(s, c.resolution)) out << "series " << s.id << " " << s.key << ": its stored inputs cannot be read\n";
    } else if (!ids.empty() || c.state == db::CheckState::AtFinest) {
      out << "series " << s.id << " " << s.key << ": " << why << "\n";
    } else {
      ++skipped;
    }
  }
  if (skipped) out << "study " << study.name << ": " << skipped << " series not converged, not checked\n";
}

void print_summary(const CheckPlan& plan, std::ostream& out) {
  for (std::size_t i = 0; i < plan.items.size(); ++i)
    out << "  series " << plan.items[i].rec.id << " " << plan.items[i].rec.key << ": "
        << check_text(plan.check(i)) << shift_note(plan.items[i].rec, plan.check(i)) << "\n";
}

}  // namespace

int converge_study(db::Store& store, const db::StudyRecord& study, const std::vector<std::int64_t>& series_ids,
                   const StudyRunOptions& options, std::ostream& out) {
  // Each checked series runs its two bracketing values at once.
  const StudyRunOptions opt = with_default_split(
      options, 2 * static_cast<int>(store.series_of_study(study.id).size()), usable_cores(), &out);
  const RunLimits limits = stored_run_limits(study.spec_text, study.spec_path);
  CheckPlan plan(opt, limits);
  select(store, study, series_ids, plan, out);
  if (plan.items.empty()) {
    if (!opt.quiet) out << "study " << study.name << ": no series to check for resolution\n";
    return 0;
  }
  DriveSettings ds;
  ds.study_id = study.id;
  ds.kind = db::RunKind::Check;
  ds.root = study_runs_root(opt, study);
  ds.spec_hash = study.spec_hash;
  ds.max_attempts = limits.max_attempts;
  ds.noun = "checks";
  ds.quiet = opt.quiet;
  ds.reuse = opt.reuse;
  ds.code_version = executor_code_version(opt);
  const std::unique_ptr<Executor> exec = executor_for(opt, study);
  const int status = drive(store, *exec, plan, ds, out);
  if (status != 0) return status;
  out << "study " << study.name << ": resolution checks\n";
  print_summary(plan, out);
  for (std::size_t i = 0; i < plan.items.size(); ++i)
    if (plan.check(i).state == db::CheckState::Failed) return 1;
  return 0;
}

namespace {

// The current studies concerned by the request, checked read-only: nothing
// is written when the file is not a study store or an id is unknown.
std::vector<db::StudyRecord> studies_to_check(const std::string& db_path, const std::vector<std::int64_t>& ids) {
  if (!fs::exists(db_path)) throw ConvergeInputError("no database at " + db_path);
  std::vector<db::StudyRecord> out;
  std::set<std::int64_t> found;
  try {
    db::Store ro = db::Store::open(db_path, db::OpenMode::ReadOnly);
    for (const auto& st : ro.studies()) {
      bool any = ids.empty();
      for (const auto& s : ro.series_of_study(st.id))
        if (!ids.empty() && wanted(ids, s.id)) {
          found.insert(s.id);
          any = true;
        }
      if (any) out.push_back(st);
    }
  } catch (const db::Error& e) {
    throw ConvergeInputError(e.what());
  }
  for (std::int64_t id : ids)
    if (!found.count(id))
      throw ConvergeInputError("no series with id " + std::to_string(id) + " in a current study of " + db_path +
                               " (`whipple query series --db " + db_path + "` lists them)");
  if (out.empty()) throw ConvergeInputError("no study in " + db_path + ": nothing to check");
  return out;
}

}  // namespace

int converge(const StudyRunOptions& opt, const std::vector<std::int64_t>& series_ids, std::ostream& out) {
  const std::vector<db::StudyRecord> studies = studies_to_check(opt.db_path, series_ids);
  db::Store store = db::Store::open(opt.db_path, db::OpenMode::ReadWrite);
  DbLock lock(opt.db_path, studies.front().name);
  int status = 0;
  for (const auto& st : studies) {
    lock.write_holder(st.name);
    status = std::max(status, converge_study(store, st, series_ids, opt, out));
    if (status == 130) break;
  }
  return status;
}

int converge_dry_run(const StudyRunOptions& opt, const std::vector<std::int64_t>& series_ids, std::ostream& out) {
  const std::vector<db::StudyRecord> studies = studies_to_check(opt.db_path, series_ids);
  db::Store store = db::Store::open(opt.db_path, db::OpenMode::ReadOnly);
  // The paper kind's model prices wall and debris-only series, the whipple
  // kind's the shots (no wall type), each from the store's own runs.
  CostModel paper = default_cost_model("paper"), shot = default_cost_model("whipple");
  calibrate_from_store(paper, store);
  calibrate_from_store(shot, store);
  int to_run = 0, done = 0, checked_series = 0;
  double seconds = 0;
  std::map<std::string, double> per_run;   // preset → seconds per run, as priced
  std::map<std::string, int> measured;     // preset → the stored runs behind that price
  for (const auto& st : studies) {
    CheckPlan plan(opt, stored_run_limits(st.spec_text, st.spec_path));
    select(store, st, series_ids, plan, out);
    out << "study " << st.name << ": resolution checks (dry run)\n";
    for (std::size_t i = 0; i < plan.items.size(); ++i) {
      plan.refresh(store, i);  // reads the series' runs: which check runs are still to run
      const DriveItem& it = plan.items[i];
      const db::ResolutionCheck& c = plan.check(i);
      const StudyVariable v = variable_of(it.rec);
      const int open = plan.remaining(i);
      const bool debris = it.rec.wall_type == "none";
      const CostModel& m = it.rec.wall_type.empty() ? shot : paper;
      const auto& table = debris ? m.debris_seconds_per_run : m.seconds_per_run;
      const auto& counts = debris ? m.debris_measured_runs : m.measured_runs;
      const auto price = table.find(c.resolution);
      const double each = price == table.end() ? 0.0 : price->second;
      const auto n = counts.find(c.resolution);
      per_run[c.resolution] = each;
      measured[c.resolution] = n == counts.end() ? 0 : n->second;
      out << "  series " << it.rec.id << " " << it.rec.key << ": at " << c.resolution << ", "
          << format_value(v, *c.safe_value) << " (safe) and " << format_value(v, *c.fail_value) << " (fails): ";
      if (it.terminal) out << check_text(c) << shift_note(it.rec, c) << "\n";
      else out << open << " to run" << (2 - open > 0 ? ", " + std::to_string(2 - open) + " done" : "") << "\n";
      ++checked_series;
      to_run += open;
      done += 2 - open;
      seconds += open * each;
    }
  }
  const StudyRunOptions split = with_default_split(opt, std::max(1, to_run), usable_cores(), nullptr);
  out << "  check runs: " << to_run << " to run, " << done << " done, in " << checked_series << " series\n";
  print_cost_per_run(out, "", per_run, measured);
  out << "  estimated cost: " << format_duration(seconds) << " of CPU; wall time with --jobs " << split.jobs
      << " --threads-per-job " << split.threads_per_job << ": about "
      << format_duration(seconds / std::max(1, split.threads_per_job) / std::max(1, split.jobs)) << "\n";
  out << "  nothing was run or written (dry run)\n";
  return 0;
}

}  // namespace whipple::study
