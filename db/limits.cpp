#include "db/limits.h"

#include <algorithm>
#include <cmath>

namespace whipple::db {

bool counts_as_failure(const SeriesRecord& s, const std::string& outcome) {
  return outcome == "P" || (outcome == "SP" && s.sp_is_failure);
}

Separation separate(const std::vector<MetricSample>& samples) {
  Separation r;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const MetricSample& x = samples[k];
    if (!x.value) continue;
    if (x.failure && (!r.min_fail || *x.value < *r.min_fail)) {
      r.min_fail = x.value;
      r.min_fail_at = k;
    }
    if (!x.failure && (!r.max_safe || *x.value > *r.max_safe)) {
      r.max_safe = x.value;
      r.max_safe_at = k;
    }
  }
  if (r.min_fail && r.max_safe) {
    r.value = 0.5 * (*r.min_fail + *r.max_safe);
    r.half_gap = 0.5 * std::abs(*r.min_fail - *r.max_safe);
    r.overlap = *r.min_fail < *r.max_safe;
  }
  return r;
}

std::optional<double> metric_value(const RunRecord& r, Metric m) {
  return m == Metric::EMax ? r.e_max : r.i_max;
}

Separation separate_runs(const SeriesRecord& s, const std::vector<RunRecord>& runs, Metric m) {
  std::vector<MetricSample> samples;
  for (const RunRecord& r : runs) {
    const bool counts = r.state == "completed" && !r.outcome.empty();
    samples.push_back({counts ? metric_value(r, m) : std::nullopt, counts_as_failure(s, r.outcome)});
  }
  return separate(samples);
}

Separating which_separate(const Separation& e, const Separation& i) {
  if (!e.value && !i.value) return Separating::Unknown;
  if (e.separates() && i.separates()) return Separating::Both;
  if (e.separates()) return Separating::EOnly;
  if (i.separates()) return Separating::IOnly;
  return Separating::Neither;
}

std::string separating_text(const Separation& e, const Separation& i, const std::string& e_name,
                            const std::string& i_name) {
  std::string t;
  switch (which_separate(e, i)) {
    case Separating::Both: t = "both"; break;
    case Separating::EOnly: t = e_name + " only"; break;
    case Separating::IOnly: t = i_name + " only"; break;
    case Separating::Neither: t = "neither"; break;
    case Separating::Unknown: return "";
  }
  if (!i.value) t += " (no " + i_name + ")";
  if (!e.value) t += " (no " + e_name + ")";
  return t;
}

std::optional<std::string> finer_resolution(const std::string& resolution) {
  if (resolution == "coarse") return "default";
  if (resolution == "default") return "fine";
  return std::nullopt;
}

const char* to_string(CheckState s) {
  switch (s) {
    case CheckState::NotApplicable: return "not applicable";
    case CheckState::AtFinest: return "at the finest preset";
    case CheckState::NotChecked: return "not checked for resolution";
    case CheckState::Incomplete: return "incomplete";
    case CheckState::Failed: return "failed";
    case CheckState::Held: return "held";
    case CheckState::Changed: return "changed";
  }
  return "?";
}

namespace {

std::optional<RunRecord> run_at(const std::vector<RunRecord>& runs, double value, const std::string& resolution) {
  for (const RunRecord& r : runs)
    if (r.value == value && r.check_resolution == resolution) return r;
  return std::nullopt;
}

std::optional<double> relative_change(const Separation& from, const Separation& to) {
  if (!from.value || !to.value || *from.value == 0) return std::nullopt;
  return (*to.value - *from.value) / *from.value;
}

// The rule over a pair of runs, per metric.
void separate_pair(const SeriesRecord& s, const RunRecord& safe, const RunRecord& fail, Separation& e,
                   Separation& i) {
  e = separate_runs(s, {safe, fail}, Metric::EMax);
  i = separate_runs(s, {safe, fail}, Metric::IMax);
}

CheckState state_of_pair(const SeriesRecord& s, const RunRecord& safe, const RunRecord& fail, std::string& message) {
  for (const RunRecord* r : {&safe, &fail})
    if (r->state == "failed") {
      message = r->message;
      return CheckState::Failed;
    }
  if (safe.state != "completed" || fail.state != "completed") return CheckState::Incomplete;
  const bool held = !counts_as_failure(s, safe.outcome) && counts_as_failure(s, fail.outcome);
  return held ? CheckState::Held : CheckState::Changed;
}

}  // namespace

ResolutionCheck derive_check(const SeriesRecord& s, const std::vector<RunRecord>& runs,
                             const std::vector<RunRecord>& checks) {
  ResolutionCheck c;
  if (s.kind != "threshold" || s.state != "converged" || !s.bracket_safe || !s.bracket_fail) return c;
  c.safe_value = s.bracket_safe;
  c.fail_value = s.bracket_fail;
  c.safe = run_at(runs, *s.bracket_safe, "");
  c.fail = run_at(runs, *s.bracket_fail, "");
  if (c.safe && c.fail) separate_pair(s, *c.safe, *c.fail, c.e_coarse, c.i_coarse);
  const auto finer = finer_resolution(s.resolution);
  if (!finer) {
    c.state = CheckState::AtFinest;
    return c;
  }
  c.resolution = *finer;
  c.safe_check = run_at(checks, *s.bracket_safe, *finer);
  c.fail_check = run_at(checks, *s.bracket_fail, *finer);
  if (!c.safe_check && !c.fail_check) {
    c.state = CheckState::NotChecked;
    return c;
  }
  if (!c.safe_check || !c.fail_check) {
    c.state = CheckState::Incomplete;
    return c;
  }
  c.state = state_of_pair(s, *c.safe_check, *c.fail_check, c.message);
  if (c.state != CheckState::Held && c.state != CheckState::Changed) return c;
  if (c.state == CheckState::Changed) {
    const bool safe_fails = counts_as_failure(s, c.safe_check->outcome);
    const bool fail_fails = counts_as_failure(s, c.fail_check->outcome);
    c.shift = safe_fails && fail_fails ? CheckShift::BothFail
              : !safe_fails && !fail_fails ? CheckShift::BothSafe
                                           : CheckShift::Inverted;
  }
  separate_pair(s, *c.safe_check, *c.fail_check, c.e_fine, c.i_fine);
  c.e_change = relative_change(c.e_coarse, c.e_fine);
  c.i_change = relative_change(c.i_coarse, c.i_fine);
  return c;
}

std::string shift_text(const SeriesRecord& s, const ResolutionCheck& c,
                       const std::function<std::string(double)>& value) {
  if (c.state != CheckState::Changed || !c.safe_value || !c.fail_value) return "";
  // Failure "above": larger values fail (velocity, mass); "below": smaller
  // ones do (wall or shield thickness).
  const bool above = s.failure_side != "below";
  switch (c.shift) {
    case CheckShift::BothFail:
      return "both fail at " + c.resolution + ": its limit there lies " + (above ? "below " : "above ") +
             value(*c.safe_value);
    case CheckShift::BothSafe:
      return "both hold at " + c.resolution + ": its limit there lies " + (above ? "above " : "below ") +
             value(*c.fail_value);
    case CheckShift::Inverted:
      return "the pair inverted at " + c.resolution + " (" + value(*c.safe_value) + " fails, " +
             value(*c.fail_value) + " holds): not one crossing there";
    case CheckShift::None: break;
  }
  return "";
}

}  // namespace whipple::db
