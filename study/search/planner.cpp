#include "study/search/planner.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <ostream>
#include <sstream>

#include "solver/checkpoint/run_checkpoint.h"
#include "study/input/units.h"
#include "study/search/run_driver.h"

namespace whipple::study {

namespace fs = std::filesystem;

db::SeriesRecord to_record(const StudySpec& study, const SeriesSpec& s, int ordinal) {
  db::SeriesRecord r;
  r.key = s.key;
  r.ordinal = ordinal;
  r.kind = s.sweep ? "sweep" : "threshold";
  r.wall_type = s.wall_type;
  r.wall_thickness_m = s.wall_thickness;
  r.projectile_mass_kg_per_m = s.projectile_mass;
  r.shield_thickness_m = s.shield_thickness;
  r.velocity_m_per_s = s.velocity;
  r.variable = s.variable.name;
  r.variable_unit = s.variable.unit;
  r.variable_unit_si = s.variable.unit_si;
  r.failure_side = s.variable.failure_side == FailureSide::Below ? "below" : "above";
  r.resolution = s.resolution;
  r.sp_is_failure = study.sp_is_failure;
  if (s.sweep) {
    std::ostringstream v;
    v.precision(17);
    v << '[';
    for (std::size_t i = 0; i < s.sweep_values.size(); ++i) v << (i ? ", " : "") << s.sweep_values[i];
    v << ']';
    r.sweep_values = v.str();
    const auto [mn, mx] = std::minmax_element(s.sweep_values.begin(), s.sweep_values.end());
    r.bracket_lo = r.bound_lo = *mn;
    r.bracket_hi = r.bound_hi = *mx;
    r.tolerance = 0;
  } else {
    r.bracket_lo = s.search.lo;
    r.bracket_hi = s.search.hi;
    r.bound_lo = s.search.bound_lo;
    r.bound_hi = s.search.bound_hi;
    r.tolerance = s.search.tolerance;
  }
  std::ostringstream in;
  in << "{\"scenario\": \"" << study.scenario << "\", \"set\": [";
  const auto ov = run_overrides(s, NAN);
  for (std::size_t i = 0; i < ov.size(); ++i) in << (i ? ", " : "") << '"' << ov[i] << '"';
  in << "], \"search_method\": \"" << study.search_method << "\"}";
  r.inputs_json = in.str();
  return r;
}


StoredInputs stored_inputs(const db::SeriesRecord& r) {
  StoredInputs in;
  in.spec.key = r.key;
  in.spec.wall_type = r.wall_type;
  in.spec.wall_thickness = r.wall_thickness_m;
  in.spec.projectile_mass = r.projectile_mass_kg_per_m;
  in.spec.shield_thickness = r.shield_thickness_m;
  in.spec.velocity = r.velocity_m_per_s;
  in.spec.variable = variable_of(r);
  in.spec.sweep = r.kind == "sweep";
  in.spec.resolution = r.resolution;
  try {
    const YAML::Node n = YAML::Load(r.inputs_json);
    in.scenario = n["scenario"].as<std::string>("");
    // run_overrides' order: the wall type, the fixed values, the resolution, then the extra pairs.
    bool extra = false;
    for (const auto& e : n["set"]) {
      const std::string kv = e.as<std::string>("");
      const auto eq = kv.find('=');
      if (extra && eq != std::string::npos) in.spec.extra_set.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
      extra = extra || kv.rfind(std::string(kResolutionSetKey) + "=", 0) == 0;
    }
  } catch (const YAML::Exception&) {
    in.scenario.clear();  // the caller reports a series it cannot rerun
  }
  return in;
}

SearchSettings search_settings(const db::SeriesRecord& r) {
  SearchSettings s;
  s.lo = r.bracket_lo;
  s.hi = r.bracket_hi;
  s.bound_lo = r.bound_lo;
  s.bound_hi = r.bound_hi;
  s.tolerance = r.tolerance;
  const StudyVariable v = variable_of(r);
  s.failure_side = v.failure_side;
  // Series stored before the option existed searched by bisection, and go on so.
  s.guided = false;
  try {
    const YAML::Node n = YAML::Load(r.inputs_json);
    s.guided = n["search_method"] && n["search_method"].as<std::string>("") == "guided";
  } catch (const YAML::Exception&) {
  }
  // A wall-thickness search changes the wall itself, and a scenario key may
  // change anything: their runs share no wall's load.
  if (!v.named || v.is(Variable::WallThickness)) s.guided = false;
  return s;
}

namespace {
// Scenario keys that change neither a run's verdict nor its loads, only how
// long it goes on after the verdict or what it writes: a series that sets one
// of them loads the same wall as one that does not. (The verdict-known stop
// leaves Ê_max and Î_max the same to the fourth digit: docs/wall_measurements.md
// "The verdict-known stop, measured".)
bool leaves_the_load(const std::string& key) {
  static const char* const kKeys[] = {"time.stop_on_perforation", "time.output_every", "time.step_history_every"};
  for (const char* k : kKeys)
    if (key == k) return true;
  return false;
}

// The wall's identity with or without its thickness.
std::string wall_text(const db::SeriesRecord& r, bool with_thickness) {
  const StudyVariable v = variable_of(r);
  if (r.wall_type == "none" || !r.wall_thickness_m || !v.named || v.is(Variable::WallThickness)) return "";
  const StoredInputs in = stored_inputs(r);
  std::ostringstream o;
  o.precision(17);
  o << r.wall_type << '|';
  if (with_thickness) o << *r.wall_thickness_m;
  o << '|' << r.resolution << '|' << r.sp_is_failure << '|' << in.scenario;
  for (const auto& [k, val] : in.spec.extra_set)
    if (!leaves_the_load(k)) o << '|' << k << '=' << val;
  return o.str();
}
}  // namespace

std::string wall_identity(const db::SeriesRecord& r) { return wall_text(r, true); }
std::string wall_family(const db::SeriesRecord& r) { return wall_text(r, false); }

std::vector<Observation> outcome_observations(const db::SeriesRecord& series,
                                              const std::vector<db::RunRecord>& runs) {
  std::vector<Observation> obs;
  for (const auto& r : runs)
    if (r.state == "completed" && !r.outcome.empty())
      obs.push_back({r.value, db::counts_as_failure(series, r.outcome), r.e_max, r.i_max});
  return obs;
}

double interpolate_limit_load(const std::vector<std::pair<double, double>>& by_thickness, double thickness) {
  std::vector<std::pair<double, double>> p = by_thickness;
  std::sort(p.begin(), p.end(), [&](const auto& x, const auto& y) {
    return std::abs(x.first - thickness) < std::abs(y.first - thickness);
  });
  if (p.size() == 1 || p[0].first == p[1].first) return p[0].second * thickness / p[0].first;
  const auto& [h0, e0] = p[0];
  const auto& [h1, e1] = p[1];
  return e0 + (e1 - e0) * (thickness - h0) / (h1 - h0);
}

namespace {
// The exponents of the debris load in the impact (velocity, mass per
// length, shield thickness): Ê_max, an energy per area, as V² m′ / H_d;
// Î_max, a momentum per area, as V m′ / H_d. A prior for where to start,
// not a result: a wrong one costs no more runs than bisection.
constexpr double kEnergyExponents[3] = {2.0, 1.0, -1.0};
constexpr double kImpulseExponents[3] = {1.0, 1.0, -1.0};
}  // namespace

std::optional<double> predicted_limit(const db::SeriesRecord& series, const LoadGuide& guide,
                                      const std::vector<ReferenceRun>& references) {
  int var = -1;
  if (series.variable == "velocity") var = 0;
  else if (series.variable == "projectile_mass") var = 1;
  else if (series.variable == "shield_thickness") var = 2;
  if (var < 0 || !(guide.target > 0)) return std::nullopt;
  const double* e = guide.metric == db::Metric::EMax ? kEnergyExponents : kImpulseExponents;
  const Impact own = impact_of(series, 1.0);  // its variable's component is replaced below
  const std::optional<double> own_c[3] = {own.velocity, own.projectile_mass, own.shield_thickness};
  std::vector<double> limits;
  for (const ReferenceRun& r : references) {
    const std::optional<double> load = guide.metric == db::Metric::EMax ? r.e_max : r.i_max;
    const std::optional<double> c[3] = {r.impact.velocity, r.impact.projectile_mass, r.impact.shield_thickness};
    if (!load || !(*load > 0) || !c[var] || !(*c[var] > 0)) continue;
    // The reference's load carried to this series' fixed components.
    double scaled = *load;
    bool complete = true;
    for (int k = 0; k < 3; ++k) {
      if (k == var) continue;
      if (!c[k] || !own_c[k] || !(*c[k] > 0) || !(*own_c[k] > 0)) { complete = false; break; }
      scaled *= std::pow(*own_c[k] / *c[k], e[k]);
    }
    if (!complete) continue;
    const double x = *c[var] * std::pow(guide.target / scaled, 1.0 / e[var]);
    if (std::isfinite(x) && x > 0) limits.push_back(x);
  }
  if (limits.empty()) return std::nullopt;
  // The median: one odd reference (a run far from its own limit, where the
  // prior scaling is worst) does not move it.
  std::sort(limits.begin(), limits.end());
  const std::size_t n = limits.size();
  return n % 2 ? limits[n / 2] : std::sqrt(limits[n / 2 - 1] * limits[n / 2]);
}

SeriesGuide same_wall_guide(db::Store& store, const db::SeriesRecord& series) {
  SeriesGuide out;
  const std::string wall = wall_identity(series), family = wall_family(series);
  if (wall.empty() || !search_settings(series).guided) return out;
  // What guides a series is fixed by the study, not by the order in which
  // runs happen to finish: finished series of other studies, and the
  // series of this study that come before it in the study file on the same
  // wall (or the same wall at another thickness). It waits for those to
  // finish before it places a value inside its bracket; the first series of
  // a wall waits for none.
  std::vector<Observation> pool = outcome_observations(series, store.runs_of_series(series.id));
  std::vector<ReferenceRun> references;  // other series' runs on this wall (any thickness)
  bool others = false;
  std::map<double, std::vector<Observation>> other_thickness;
  for (const auto& study : store.studies())
    for (const auto& s : store.series_of_study(study.id)) {
      if (s.id == series.id) continue;
      const bool same = wall_identity(s) == wall, kin = !same && wall_family(s) == family;
      if (!same && !kin) continue;
      const bool before = s.study_id == series.study_id && s.ordinal < series.ordinal;
      if (s.study_id == series.study_id && !before) continue;
      if (!s.ended()) {
        if (before) out.waiting_for = s.key;
        continue;
      }
      const auto runs = store.runs_of_series(s.id);
      const auto obs = outcome_observations(s, runs);
      for (const auto& r : runs)
        if (r.state == "completed" && !r.outcome.empty())
          references.push_back({impact_of(s, r.value), r.e_max, r.i_max});
      if (same) {
        pool.insert(pool.end(), obs.begin(), obs.end());
        others = others || !obs.empty();
      } else {
        auto& v = other_thickness[*s.wall_thickness_m];
        v.insert(v.end(), obs.begin(), obs.end());
      }
    }
  if (!out.waiting_for.empty()) return out;
  // The series' own runs alone say nothing bisection does not know.
  if (others) {
    out.guide = load_guide(pool);
    if (out.guide) out.guide->predicted_limit = predicted_limit(series, *out.guide, references);
    return out;
  }
  // Else Ê_max,b of the same wall at other thicknesses, interpolated in
  // thickness (through zero from a single one): an estimate, which the
  // search's guard makes safe to use.
  std::vector<std::pair<double, double>> known;
  for (const auto& [h, obs] : other_thickness) {
    const MetricAtLimit e = metric_at_limit(obs, db::Metric::EMax);
    if (e.separates()) known.emplace_back(h, *e.value);
  }
  if (known.empty()) return out;
  const double target = interpolate_limit_load(known, *series.wall_thickness_m);
  if (target > 0) {
    out.guide = LoadGuide{db::Metric::EMax, target, std::nullopt};
    out.guide->predicted_limit = predicted_limit(series, *out.guide, references);
  }
  return out;
}

std::vector<double> sweep_values(const db::SeriesRecord& r) {
  std::vector<double> out;
  try {
    const YAML::Node n = YAML::Load(r.sweep_values);
    for (const auto& e : n) out.push_back(e.as<double>());
  } catch (...) {
  }
  return out;
}

SeriesProgress derive_progress(const db::SeriesRecord& series, const std::vector<db::RunRecord>& runs,
                               const SeriesGuide& guidance) {
  const std::optional<LoadGuide>& guide = guidance.guide;
  SeriesProgress p;
  std::vector<Observation> obs;
  bool missing_outcome = false;
  double missing_value = 0;
  for (const auto& r : runs) {
    if (r.state == "completed") {
      ++p.completed;
      if (series.kind == "threshold" && r.outcome.empty() && !missing_outcome) {
        missing_outcome = true;
        missing_value = r.value;
      }
      const bool failure = db::counts_as_failure(series, r.outcome);
      // The metrics at the limit need an outcome: debris-only runs keep
      // their Ê_max and Î_max but have no side.
      if (!r.outcome.empty() || series.kind == "sweep")
        obs.push_back({r.value, failure, r.outcome.empty() ? std::nullopt : r.e_max,
                       r.outcome.empty() ? std::nullopt : r.i_max});
    } else if (r.state == "running") {
      ++p.running;
    } else if (r.state == "failed") {
      ++p.failed;
    } else if (r.state == "pending") {
      ++p.pending;
    }
  }
  const StudyVariable var = variable_of(series);
  SearchStatus st = series.kind == "sweep" ? derive_sweep(sweep_values(series), obs)
                                           : derive_search(search_settings(series), obs, guide);
  // A guided value depends on other series' runs, which may have completed
  // since it was proposed: a series with a run in flight keeps wanting that
  // value (after a kill too), so what it asked for is what it runs.
  // (Before its first run the search proposes two values, the bracket's
  // ends, and the series still waits: its guided start needs the guide.)
  bool waiting = false;
  if (series.kind == "threshold" && st.state == SearchState::Searching && (st.next.size() == 1 || runs.empty())) {
    std::vector<double> flying;
    for (const auto& r : runs)
      if (r.state == "running" || r.state == "pending") flying.push_back(r.value);
    if (!flying.empty()) {
      st.next = flying;
    } else if (!guidance.waiting_for.empty() && (runs.empty() || (st.safe && st.fail))) {
      // Before its first run (its guided start needs the guide) or, with its
      // bracket's ends run, before a value inside it: the series waits.
      st.next.clear();
      waiting = true;
    }
  }
  p.safe = st.safe;
  p.fail = st.fail;
  p.threshold = st.threshold;
  p.threshold_uncertainty = st.threshold_uncertainty;
  p.e_max_b = metric_at_limit(obs, db::Metric::EMax);
  p.i_max_b = metric_at_limit(obs, db::Metric::IMax);
  p.message = st.message;
  if (missing_outcome) {
    p.state = "failed";
    p.message = "the run at " + format_value(var, missing_value) +
                " has no outcome (P/SP/NP): a threshold search needs a rear wall in the scenario";
    return p;
  }
  // A value the search needs whose run has used up its attempts blocks the
  // series; the other series go on.
  std::vector<double> next;
  const db::RunRecord* blocked = nullptr;
  for (double v : st.next) {
    const auto it = std::find_if(runs.begin(), runs.end(), [&](const db::RunRecord& r) { return r.value == v; });
    if (it != runs.end() && it->state == "failed") {
      if (!blocked) blocked = &*it;
      continue;
    }
    next.push_back(v);
  }
  switch (st.state) {
    case SearchState::Searching:
      if (blocked && (series.kind == "threshold" || next.empty())) {
        p.state = "failed";
        p.message = "run " + std::to_string(blocked->seq) + " at " +
                    format_value(var, blocked->value) +
                    " failed after " + std::to_string(blocked->attempts) + " attempts: " +
                    blocked->message;
        if (series.kind == "threshold") next.clear();
      } else {
        p.state = runs.empty() ? "pending" : "searching";
        if (waiting) p.message = "waiting for " + guidance.waiting_for + " (its Ê_max,b guides this search)";
      }
      break;
    case SearchState::Converged: p.state = series.kind == "sweep" ? "done" : "converged"; break;
    case SearchState::NoLimitInRange: p.state = "no_limit"; break;
    case SearchState::Inconsistent: p.state = "inconsistent"; break;
  }
  p.next = std::move(next);
  return p;
}

void apply_progress(db::SeriesRecord& r, const SeriesProgress& p) {
  r.state = p.state;
  r.bracket_safe = p.safe;
  r.bracket_fail = p.fail;
  r.threshold = p.threshold;
  r.threshold_uncertainty = p.threshold_uncertainty;
  r.e_max_b = p.e_max_b.value;
  r.e_max_b_uncertainty = p.e_max_b.half_gap;
  r.e_max_overlap = p.e_max_b.overlap;
  r.i_max_b = p.i_max_b.value;
  r.i_max_b_uncertainty = p.i_max_b.half_gap;
  r.i_max_overlap = p.i_max_b.overlap;
  r.message = p.message;
}

CostModel default_cost_model(const std::string& scenario_kind) {
  CostModel m;
  m.kind = scenario_kind;
  // The JSC validation study's coarse runs: 82-148 s, mean 105 s on one core
  // (11 runs); the default shot 970 CPU s; fine scaled by 12x per halving.
  if (scenario_kind == "whipple") m.seconds_per_run = {{"coarse", 105.0}, {"default", 970.0}, {"fine", 12000.0}};
  return m;
}

void calibrate_from_store(CostModel& model, db::Store& store) {
  using Class = db::Store::CostClass;
  for (const auto& [res, mean, n] :
       store.wall_seconds_by_resolution(model.kind == "whipple" ? Class::Whipple : Class::PaperWall)) {
    model.seconds_per_run[res] = mean;
    model.measured_runs[res] = n;
  }
  if (model.kind == "whipple") return;
  for (const auto& [res, mean, n] : store.wall_seconds_by_resolution(Class::DebrisOnly)) {
    model.debris_seconds_per_run[res] = mean;
    model.debris_measured_runs[res] = n;
  }
}

std::vector<SeriesPlan> plan_study(const StudySpec& study, const CostModel& model) {
  std::vector<SeriesPlan> out;
  for (const auto& s : study.series) {
    SeriesPlan p;
    p.key = s.key;
    const bool debris_only = model.kind != "whipple" && s.debris_only();
    const auto& costs = debris_only ? model.debris_seconds_per_run : model.seconds_per_run;
    const auto it = costs.find(s.resolution);
    p.seconds_per_run = it == costs.end() ? 0 : it->second;
    p.debris_only = debris_only;
    if (s.sweep) {
      p.expected_runs = p.max_runs = static_cast<int>(s.sweep_values.size());
      p.description = "sweep " + s.variable.name + " over " +
                      std::to_string(s.sweep_values.size()) + " values";
    } else {
      p.expected_runs = bisection_runs(s.search);
      p.max_runs = max_search_runs(s.search);
      p.description = s.variable.name + " in [" +
                      format_value(s.variable, s.search.lo) + ", " +
                      format_value(s.variable, s.search.hi) + "] to " +
                      format_value(s.variable, s.search.tolerance);
      if (s.search.bound_lo != s.search.lo || s.search.bound_hi != s.search.hi)
        p.description += ", widening within [" + format_value(s.variable, s.search.bound_lo) +
                         ", " + format_value(s.variable, s.search.bound_hi) + "]";
    }
    out.push_back(std::move(p));
  }
  return out;
}

void count_computed_runs(std::vector<SeriesPlan>& plan, const StudySpec& study, db::Store& store,
                         const std::string& reuse, const std::string& code_version) {
  for (std::size_t k = 0; k < plan.size() && k < study.series.size(); ++k) {
    const SeriesSpec& s = study.series[k];
    const std::vector<double> first =
        s.sweep ? s.sweep_values : std::vector<double>{s.search.lo, s.search.hi};
    int computed = 0;
    for (double v : first) {
      RunRequest q;
      q.scenario = study.scenario;
      q.overrides = run_overrides(s, v);
      if (find_reusable(store, input_fingerprint(q), reuse, code_version)) ++computed;
    }
    plan[k].computed_runs = std::min(computed, plan[k].expected_runs);
  }
}

void print_cost_per_run(std::ostream& out, const char* what, const std::map<std::string, double>& seconds,
                        const std::map<std::string, int>& measured) {
  out << "  cost per run" << what << " (one core):";
  for (const auto& [res, sec] : seconds) {
    const auto m = measured.find(res);
    out << "  " << res << " " << format_duration(sec)
        << (m != measured.end() && m->second > 0
                ? " (mean of " + std::to_string(m->second) + (m->second == 1 ? " stored run)" : " stored runs)")
                : " (default estimate)");
  }
  out << "\n";
}

void print_plan(std::ostream& out, const StudySpec& study, const std::vector<SeriesPlan>& plan,
                const CostModel& model, int jobs, int threads_per_job) {
  out << "study " << study.name << " (" << study.file << ")\n"
      << "  scenario  " << study.scenario << "\n"
      << "  hash      " << study.hash.substr(0, 16) << "\n"
      << "  series    " << plan.size() << "\n\n";
  std::size_t w = 6;
  for (const auto& p : plan) w = std::max(w, p.key.size());
  char line[512];
  std::snprintf(line, sizeof line, "  %-*s  %8s  %8s  %s\n", static_cast<int>(w), "series",
                "expected", "at most", "search");
  out << line;
  int expected = 0, most = 0, computed = 0;
  double cost_expected = 0, cost_most = 0;
  for (const auto& p : plan) {
    const std::string known =
        p.computed_runs > 0 ? " (" + std::to_string(p.computed_runs) + " computed before)" : "";
    std::snprintf(line, sizeof line, "  %-*s  %8d  %8d  %s%s\n", static_cast<int>(w), p.key.c_str(),
                  p.expected_runs, p.max_runs, p.description.c_str(), known.c_str());
    out << line;
    expected += p.expected_runs;
    most += p.max_runs;
    computed += p.computed_runs;
    cost_expected += (p.expected_runs - p.computed_runs) * p.seconds_per_run;
    cost_most += (p.max_runs - p.computed_runs) * p.seconds_per_run;
  }
  out << "\n  runs: " << expected << " expected, at most " << most;
  if (computed > 0)
    out << "; " << computed << " of them computed before (their results are reused, at no cost)";
  out << "\n";
  // Bisection's count, an upper bound for the guided search: what guides a
  // series is other series' runs, unknown before they run.
  if (study.search_method == "guided")
    out << "  (expected: bisection's runs; the guided search takes as many for the first series on a wall\n"
           "   and fewer for those after it where the wall's limit load holds: docs/studies.md \"Fewer runs per limit\")\n";
  print_cost_per_run(out, "", model.seconds_per_run, model.measured_runs);
  if (std::any_of(plan.begin(), plan.end(), [](const SeriesPlan& p) { return p.debris_only; }))
    print_cost_per_run(out, ", debris only", model.debris_seconds_per_run, model.debris_measured_runs);
  // A run on M threads is taken as M times faster (an upper bound on speed).
  const double speed = std::max(1, threads_per_job);
  out << "  estimated cost: " << format_duration(cost_expected) << " of CPU expected, at most "
      << format_duration(cost_most) << "; wall time with --jobs " << jobs << " --threads-per-job "
      << threads_per_job << ": about " << format_duration(cost_expected / speed / std::max(1, jobs))
      << " (at most " << format_duration(cost_most / speed / std::max(1, jobs)) << ")\n";
  out << "  nothing was run or written (dry run)\n";
}

namespace {

std::string metric_text(const MetricAtLimit& m, double scale) {
  if (!m.value) return "";
  char b[64];
  std::snprintf(b, sizeof b, "%.4g ± %.2g", *m.value * scale, *m.half_gap * scale);
  return b;
}

std::string percent(const std::optional<double>& x) {
  if (!x) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "%+.1f%%", *x * 100);
  return b;
}

int completed_checks(const db::ResolutionCheck& c) {
  int n = 0;
  for (const auto* r : {&c.safe_check, &c.fail_check}) n += *r && (*r)->state == "completed";
  return n;
}

// Debris only: the range of the threat's Ê_max over the sweep.
std::string sweep_e_max_range(const std::vector<db::RunRecord>& runs) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& r : runs)
    if (r.state == "completed" && r.e_max) {
      lo = std::min(lo, *r.e_max);
      hi = std::max(hi, *r.e_max);
    }
  if (lo > hi) return "";
  char b[96];
  std::snprintf(b, sizeof b, "E_max %.4g .. %.4g", lo * 1e-6, hi * 1e-6);
  return b;
}

struct StatusRow {
  std::vector<std::string> cells;
  std::string note;
};

StatusRow status_row(const db::SeriesRecord& s, const std::vector<db::RunRecord>& runs,
                     const std::vector<db::RunRecord>& checks) {
  const SeriesProgress p = derive_progress(s, runs);
  const StudyVariable v = variable_of(s);
  auto f = [&](const std::optional<double>& x) { return x ? format_value(v, *x) : std::string("?"); };
  const std::string bracket = s.kind == "sweep"
                                  ? std::to_string(p.completed) + "/" + std::to_string(sweep_values(s).size()) + " values"
                                  : f(p.safe) + " .. " + f(p.fail);
  const std::string counts =
      std::to_string(p.completed) + "/" + std::to_string(p.running) + "/" + std::to_string(p.failed);
  const std::string threshold =
      p.threshold ? format_value(v, *p.threshold) + " ± " + format_value(v, *p.threshold_uncertainty) : "";
  std::string emaxb = metric_text(p.e_max_b, 1e-6);
  if (emaxb.empty() && s.kind == "sweep") emaxb = sweep_e_max_range(runs);
  // The check of the series as derived from its runs, like the rest of the row.
  db::SeriesRecord derived = s;
  apply_progress(derived, p);
  const db::ResolutionCheck check = db::derive_check(derived, runs, checks);
  StatusRow row{{s.key, p.state, bracket, counts, threshold, emaxb, metric_text(p.i_max_b, 1e-3),
                 db::separating_text(p.e_max_b, p.i_max_b, "E_max", "I_max"), check_text(check)},
                ""};
  std::vector<std::string> notes;
  if (p.e_max_b.overlap) notes.push_back("OVERLAP: E_max does not separate P from NP here");
  if (p.i_max_b.overlap) notes.push_back("OVERLAP: I_max does not separate P from NP here");
  if (!p.message.empty()) notes.push_back(p.message);
  if (!check.message.empty()) notes.push_back("check: " + check.message);
  const std::string shift = db::shift_text(s, check, [&](double x) { return format_value(v, x); });
  if (!shift.empty()) notes.push_back("check: " + shift);
  for (const auto& n : notes) row.note += (row.note.empty() ? "" : "; ") + n;
  return row;
}

void print_rows(std::ostream& out, const std::vector<StatusRow>& rows) {
  std::vector<std::size_t> w(rows.front().cells.size(), 0);
  for (const auto& r : rows)
    for (std::size_t k = 0; k < w.size(); ++k) w[k] = std::max(w[k], r.cells[k].size());
  for (const auto& r : rows) {
    out << " ";
    for (std::size_t k = 0; k < w.size(); ++k) {
      out << ' ' << r.cells[k];
      if (k + 1 < w.size()) out << std::string(w[k] - r.cells[k].size(), ' ');
    }
    if (!r.note.empty()) out << "  " << r.note;
    out << "\n";
  }
}

}  // namespace

std::string check_text(const db::ResolutionCheck& c) {
  using db::CheckState;
  switch (c.state) {
    case CheckState::NotApplicable: return "";
    case CheckState::AtFinest: return "at fine: cannot be checked";
    case CheckState::NotChecked: return "not checked";
    case CheckState::Incomplete: return c.resolution + ": " + std::to_string(completed_checks(c)) + "/2 runs done";
    case CheckState::Failed: return c.resolution + ": a check run FAILED";
    case CheckState::Held:
    case CheckState::Changed:
      return std::string(c.state == CheckState::Held ? "held" : "CHANGED") + " at " + c.resolution +
             " (E_max,b " + percent(c.e_change) + ", I_max,b " + percent(c.i_change) + ")";
  }
  return "";
}

void print_status(std::ostream& out, db::Store& store, const db::StudyRecord& study) {
  out << "study " << study.name << "  (file " << study.spec_path << ", hash "
      << study.spec_hash.substr(0, 12) << ", created " << study.created_at << ")\n";
  std::map<std::int64_t, std::vector<db::RunRecord>> by_series, checks;
  std::map<std::string, int> by_state, check_states;
  for (const auto& r : store.runs_of_study(study.id)) {
    by_series[r.series_id].push_back(r);
    ++by_state[r.state];
  }
  for (const auto& r : store.runs_of_study(study.id, db::RunKind::Check)) {
    checks[r.series_id].push_back(r);
    ++check_states[r.state];
  }
  std::vector<StatusRow> rows = {{{"series", "state", "bracket (safe .. fails)", "runs c/r/f", "threshold",
                                   "E_max,b [MJ/m^2]", "I_max,b [kN s/m^2]", "separates", "resolution check"},
                                  ""}};
  for (const auto& s : store.series_of_study(study.id)) rows.push_back(status_row(s, by_series[s.id], checks[s.id]));
  print_rows(out, rows);
  auto counts = [&](const char* what, std::map<std::string, int>& m) {
    out << "  " << what << ":";
    for (const char* st : {"completed", "running", "pending", "failed", "cancelled"})
      out << " " << st << " " << (m.count(st) ? m[st] : 0);
    out << "\n";
  };
  counts("runs by state", by_state);
  if (!check_states.empty()) counts("check runs by state", check_states);
  print_runs_in_progress(out, store, study);
}

void print_runs_in_progress(std::ostream& out, db::Store& store, const db::StudyRecord& study) {
  namespace ck = solver::checkpoint;
  std::map<std::int64_t, std::string> series_key;
  for (const auto& s : store.series_of_study(study.id)) series_key[s.id] = s.key;
  std::vector<std::string> lines;
  for (db::RunKind kind : {db::RunKind::Search, db::RunKind::Check}) {
    for (const auto& r : store.runs_of_study(study.id, kind)) {
      if (r.state != "running" && r.state != "pending") continue;
      const fs::path file = fs::path(r.run_dir) / ck::kFileName;
      std::error_code ec;
      const bool have = !r.run_dir.empty() && fs::exists(file, ec);
      if (r.state == "pending" && !have) continue;  // not started yet
      std::string line = "    run " + std::to_string(r.id) + " " + series_key[r.series_id] +
                         (r.check_resolution.empty() ? "" : " (check at " + r.check_resolution + ")") + ": " +
                         (r.state == "running" ? "running" : "interrupted");
      if (!have) {
        line += ", no checkpoint yet";
      } else {
        try {
          const ck::CheckpointHeader h = ck::read_header(file);
          line += ", checkpoint at t = " + format_sim_time(h.time) + " of " + format_sim_time(h.end_time) +
                  " (step " + std::to_string(h.step) + ", written " + h.written_at + ")";
        } catch (const ck::CheckpointError& e) {
          line += std::string(", checkpoint unreadable (") + e.what() + "): it runs again from t = 0";
        }
      }
      lines.push_back(line);
    }
  }
  if (lines.empty()) return;
  out << "  runs in progress:\n";
  for (const auto& l : lines) out << l << "\n";
}

}  // namespace whipple::study
