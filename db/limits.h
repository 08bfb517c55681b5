#pragma once
// The rules that turn a series' stored runs into its limit metrics and its
// resolution check. Pure functions of the records, no SQL: they sit beside
// the store because study/ (planner, orchestrator, converge) and reports/
// both apply them, and db/ is the one layer both depend on.
//
// The separation rule (docs/studies.md "Metrics"): for a metric m (Ê_max,
// Î_max), m_b is the midpoint between the smallest m of the failing runs and
// the largest m of the non-failing runs; half their gap is its uncertainty.
// When the smallest failing value lies below the largest non-failing one the
// metric does not separate the outcomes of that series: overlap is set, and
// the value is still given (reported, never hidden).
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "db/store.h"

namespace whipple::db {

// P is failure; SP too where the series counts it.
bool counts_as_failure(const SeriesRecord& s, const std::string& outcome);

// One run's value of a metric (absent: the run did not record it) and its side.
struct MetricSample {
  std::optional<double> value;
  bool failure = false;
};

struct Separation {
  std::optional<double> value, half_gap;       // m_b and its uncertainty
  std::optional<double> min_fail, max_safe;    // the two values that define it
  std::optional<std::size_t> min_fail_at, max_safe_at;  // their indices among the samples
  bool overlap = false;
  bool separates() const { return value.has_value() && !overlap; }
};
// The one home of the separation rule; samples without a value are skipped.
Separation separate(const std::vector<MetricSample>& samples);

enum class Metric { EMax, IMax };
std::optional<double> metric_value(const RunRecord& r, Metric m);
// The rule over the completed runs of a series that have an outcome;
// indices refer to `runs`.
Separation separate_runs(const SeriesRecord& s, const std::vector<RunRecord>& runs, Metric m);

// Which metrics separate the outcomes of a series. Unknown: neither metric
// has a value (a side has no run yet, or no run recorded the metric).
enum class Separating { Both, EOnly, IOnly, Neither, Unknown };
Separating which_separate(const Separation& e, const Separation& i);
// "both", "E only", "I only", "neither" with the metrics' names as given,
// and "(no I)" where only one metric has a value (older results have no
// Î_max); "" when neither has one.
std::string separating_text(const Separation& e, const Separation& i, const std::string& e_name,
                            const std::string& i_name);

// --- the resolution check of a series ---------------------------------------
// The next finer resolution preset: coarse → default → fine; none after fine.
std::optional<std::string> finer_resolution(const std::string& resolution);

enum class CheckState {
  NotApplicable,  // not a converged threshold search: no bracket to check
  AtFinest,       // already at fine: cannot be checked
  NotChecked,     // no check run yet
  Incomplete,     // check runs pending or running
  Failed,         // a check run used up its attempts
  Held,           // both bracketing verdicts unchanged at the finer preset
  Changed,        // a bracketing verdict changed
};
const char* to_string(CheckState s);

// Which way a changed check moved the limit: both values fail at the finer
// preset (its limit lies on the safe side of the pair), both are safe (on
// the failing side), or the pair inverted (the safe value fails, the
// failing one holds: not one crossing at the finer preset).
enum class CheckShift { None, BothFail, BothSafe, Inverted };

struct ResolutionCheck {
  CheckState state = CheckState::NotApplicable;
  std::string resolution;                  // the finer preset
  std::optional<double> safe_value, fail_value;  // the bracketing pair (the series' bracket)
  std::optional<RunRecord> safe, fail;           // the pair at the series' preset
  std::optional<RunRecord> safe_check, fail_check;  // the pair at the finer preset
  // The rule over each pair (the coarse pair, the finer pair), per metric.
  Separation e_coarse, e_fine, i_coarse, i_fine;
  // (finer − coarse) / coarse, where both pairs give a value.
  std::optional<double> e_change, i_change;
  CheckShift shift = CheckShift::None;     // set when the check changed
  std::string message;                     // a failed check run's message
};
// `runs` are the series' own runs, `checks` its check runs (any preset; only
// those at the finer preset count).
ResolutionCheck derive_check(const SeriesRecord& s, const std::vector<RunRecord>& runs,
                             const std::vector<RunRecord>& checks);

// Where a changed check puts the limit at the finer preset, in words ("both
// fail at default: its limit there lies below 6.0625 km/s"), with the series'
// values written by `value`; "" unless the check changed.
std::string shift_text(const SeriesRecord& s, const ResolutionCheck& c,
                       const std::function<std::string(double)>& value);

}  // namespace whipple::db
