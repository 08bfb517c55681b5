#pragma once
// From a study spec to the store's series records, and the dry run of
// `whipple plan`: how many runs each series may take and what that costs.
// Also the derivation of a series' state from its runs, shared by the
// orchestrator (what to run next) and `whipple status` (what to show).
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "db/store.h"
#include "study/input/study_spec.h"
#include "study/search/predict.h"
#include "study/search/threshold_search.h"

namespace whipple::study {

db::SeriesRecord to_record(const StudySpec& study, const SeriesSpec& s, int ordinal);
SearchSettings search_settings(const db::SeriesRecord& r);
std::vector<double> sweep_values(const db::SeriesRecord& r);
// A stored series as a spec again (for its run_overrides) and its scenario,
// from the record alone: what `whipple converge` reruns. The scenario is
// empty when the stored inputs cannot be read.
struct StoredInputs {
  SeriesSpec spec;
  std::string scenario;
};
StoredInputs stored_inputs(const db::SeriesRecord& r);

// Where a series stands, derived from its runs alone.
struct SeriesProgress {
  std::string state;            // pending|searching|converged|no_limit|inconsistent|failed|done
  std::vector<double> next;     // values to run now
  std::optional<double> safe, fail;
  std::optional<double> threshold, threshold_uncertainty;
  MetricAtLimit e_max_b, i_max_b;
  std::string message;
  int completed = 0, running = 0, failed = 0, pending = 0;
  bool terminal() const { return state != "pending" && state != "searching"; }
};
// What guides a series' search: a load guide, or the series of the same
// study it waits for before it places a value inside its bracket.
struct SeriesGuide {
  std::optional<LoadGuide> guide;
  std::string waiting_for;  // a series key; "" when not waiting
};
// `failed` runs have used up their attempts; `max_attempts` is for messages.
SeriesProgress derive_progress(const db::SeriesRecord& series, const std::vector<db::RunRecord>& runs,
                               const SeriesGuide& guidance = {});

// The wall a series' runs load (type, thickness, preset, SP rule, scenario,
// extra settings, less those that only change when a run stops or what it
// writes); "" for debris only and wall-thickness searches.
std::string wall_identity(const db::SeriesRecord& r);
// The same without the thickness: the walls whose Ê_max,b at other
// thicknesses can be interpolated to this one.
std::string wall_family(const db::SeriesRecord& r);
// Ê_max,b at `thickness` from (thickness, Ê_max,b) pairs: linear through the
// two nearest, or proportional to the thickness from a single one.
double interpolate_limit_load(const std::vector<std::pair<double, double>>& by_thickness, double thickness);
// The load guide of a guided series (docs/studies.md "Fewer runs per limit"):
// from the finished series on the same wall of other studies in the store
// and the earlier series of its own study (it waits for those to finish),
// its own runs included; none when no such series has a run with an
// outcome, or no metric separates them (then Ê_max,b of the same wall at
// other thicknesses, interpolated, when known).
SeriesGuide same_wall_guide(db::Store& store, const db::SeriesRecord& series);

// A completed run of another series on the wall, with its impact and loads.
struct ReferenceRun {
  Impact impact;
  std::optional<double> e_max, i_max;
};
// Where this series' load reaches guide.target: each reference's load
// carried to the series' impact by the debris-load scaling (Ê ∝ V² m′/H_d,
// Î ∝ V m′/H_d), solved for the series variable, the median over the
// references; none when the series' variable is not an impact one or an
// impact component is unknown.
std::optional<double> predicted_limit(const db::SeriesRecord& series, const LoadGuide& guide,
                                      const std::vector<ReferenceRun>& references);
void apply_progress(db::SeriesRecord& r, const SeriesProgress& p);

// Estimated seconds of one run per resolution preset, on one core, for a
// study's scenario kind. Paper kind, with the wall-decided end (near-limit
// runs last to 300-450 µs, docs/wall_measurements.md "Where a near-limit
// run's time goes"): default, the mean of the 11 default runs of the
// laminate calibration (Type 1, 16 mm: 1557-3426 s, mean 2337 s,
// docs/materials.md "Strength scale"); coarse, the middle of its coarse runs
// (190-420 s); fine, 77 CPU s per simulated µs once the wall wakes
// (docs/performance.md) over about 300 µs. Debris-only series of the paper
// kind (`wall_type: none`): the 4 km/s shot at coarse, 17 CPU s to its end
// at 177 µs, the others scaled by 9.4 per halving as the wall runs. Whipple
// kind: the measured shots of the JSC validation study (docs/whipple.md
// "Measured").
struct CostModel {
  std::string kind = "paper";  // the study's scenario kind; only `whipple` series have no wall type
  std::map<std::string, double> seconds_per_run = {
      {"coarse", 300.0}, {"default", 2340.0}, {"fine", 24000.0}};
  std::map<std::string, int> measured_runs;  // how many stored runs each figure came from
  // Debris-only series of the paper kind.
  std::map<std::string, double> debris_seconds_per_run = {
      {"coarse", 20.0}, {"default", 160.0}, {"fine", 1500.0}};
  std::map<std::string, int> debris_measured_runs;
};
CostModel default_cost_model(const std::string& scenario_kind);
// Updates the model from the wall times of completed runs in a database, of
// studies of the model's kind.
void calibrate_from_store(CostModel& model, db::Store& store);

struct SeriesPlan {
  std::string key;
  std::string description;  // "velocity in [2, 4] km/s to 0.05 km/s"
  int expected_runs = 0;    // when the first bracket straddles the limit
  int max_runs = 0;         // the worst case, widening included
  double seconds_per_run = 0;
  int computed_runs = 0;    // of its first runs, those the store already has (reused at no cost)
  bool debris_only = false; // `wall_type: none`: costed as a debris-only run
};
std::vector<SeriesPlan> plan_study(const StudySpec& study, const CostModel& model);
// Counts, for each series, its first runs (the bracket ends of a search,
// every value of a sweep) that a store already holds: a completed run with
// the same input fingerprint whose result is still on disk, under the
// `reuse` rule for `code_version` (docs/studies.md "Runs already computed").
// A guided search that starts inside its bracket is counted at its ends.
void count_computed_runs(std::vector<SeriesPlan>& plan, const StudySpec& study, db::Store& store,
                         const std::string& reuse, const std::string& code_version);
// "  cost per run<what> (one core):  coarse 5 min 00 s (mean of 98 stored runs) ...":
// each preset's price, and whether stored runs or the default gave it.
void print_cost_per_run(std::ostream& out, const char* what, const std::map<std::string, double>& seconds,
                        const std::map<std::string, int>& measured);
void print_plan(std::ostream& out, const StudySpec& study, const std::vector<SeriesPlan>& plan,
                const CostModel& model, int jobs, int threads_per_job);

// The state of a stored study: per series its state, bracket, runs,
// threshold, Ê_max,b and Î_max,b (each with its overlap note), which of them
// separate the outcomes, and the resolution check; then the runs per state.
// Derived from the runs, as the orchestrator derives it.
void print_status(std::ostream& out, db::Store& store, const db::StudyRecord& study);
// The runs that are running or were interrupted, with the simulated time of
// their last checkpoint and when it was written (part of print_status).
void print_runs_in_progress(std::ostream& out, db::Store& store, const db::StudyRecord& study);
// One line on a series' resolution check: "held at default (E_max,b +1.2%, I_max,b -0.4%)", ...
std::string check_text(const db::ResolutionCheck& c);

}  // namespace whipple::study
