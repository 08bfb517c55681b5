#pragma once
// Resolution checks (docs/studies.md "Resolution checks"): the two runs that
// bracket a converged series' threshold (its largest non-failing and its
// smallest failing value) run again at the next finer resolution preset
// (coarse → default → fine) through the same driver as the study's own runs,
// stored as check runs of the series (never part of its search). The check
// holds when both verdicts are unchanged; how far Ê_max,b and Î_max,b moved
// is the rule over the finer pair against the rule over the pair at the
// series' preset (db::derive_check). The store is the state: a killed check
// resumes without redoing a finished check run.
#include <cstdint>
#include <iosfwd>
#include <stdexcept>
#include <vector>

#include "db/store.h"
#include "study/search/orchestrator.h"

namespace whipple::study {

// Bad input to `whipple converge` (no store, not a study store, an unknown
// series id): exit status 2, nothing written.
class ConvergeInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The checks of the study's series given by id (none: every series of the
// study), with the database open and locked. Returns 0 when every check
// ended (held or changed), 1 when a check run failed after its attempts,
// 130 when interrupted.
int converge_study(db::Store& store, const db::StudyRecord& study, const std::vector<std::int64_t>& series_ids,
                   const StudyRunOptions& opt, std::ostream& out);

// `whipple converge --db FILE [--series ID]...`: checks the request against
// the store read-only first (throws ConvergeInputError), then takes the
// database's lock and runs the checks of every current study concerned.
int converge(const StudyRunOptions& opt, const std::vector<std::int64_t>& series_ids, std::ostream& out);

// `whipple converge --dry-run`: the check runs that `converge` would run (the
// series, the preset, the two values, those already done) and their cost at
// the store's mean wall time per preset (or the defaults, as `whipple
// plan`). Reads the store only; no lock, nothing written. Returns 0.
int converge_dry_run(const StudyRunOptions& opt, const std::vector<std::int64_t>& series_ids, std::ostream& out);

}  // namespace whipple::study
