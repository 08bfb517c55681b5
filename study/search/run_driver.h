#pragma once
// Drives a set of runs to their ends through an executor, with the store as
// the state: the loop `whipple run` (the series' searches) and `whipple
// converge` (their resolution checks) share. Each pass derives every changed
// item from its stored runs, starts the runs the items want while the
// executor has free slots (all of one pass at once: one job array on a
// cluster) and commits each run's end together with its item's new state.
// A run is recorded as running before it starts; killed at any moment, the
// next drive adopts or reruns what was left running and never redoes a
// finished run.
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "db/store.h"
#include "study/executors/executor.h"

namespace whipple::study {

// One series as the driver sees it: its own runs, or its check runs at one preset.
struct DriveItem {
  db::SeriesRecord rec;
  std::string check_resolution;     // "": the series' own runs; else its check runs at this preset
  std::string label;                // how messages name it
  std::vector<db::RunRecord> runs;  // as last read (refresh)
  std::vector<double> wanted;       // values to run now
  std::string state;                // for messages
  bool terminal = false;
  bool dirty = true;
};

// What to run: the items and how to derive them.
class DrivePlan {
 public:
  virtual ~DrivePlan() = default;
  // Re-reads item i's runs from the store and derives its wanted values,
  // state and terminal flag (inside the driver's transaction); returns the
  // event to print, or "".
  virtual std::string refresh(db::Store& store, std::size_t i) = 0;
  // The executor's request for a run of item i.
  virtual RunRequest request(std::size_t i, const db::RunRecord& run) const = 0;
  // Runs item i may still take, for the ETA.
  virtual int remaining(std::size_t i) const = 0;

  std::vector<DriveItem> items;
};

struct DriveSettings {
  std::int64_t study_id = 0;
  db::RunKind kind = db::RunKind::Search;
  std::string root;             // ROOT/series-NNNN[/check-PRESET]/VARIABLE-VALUE
  std::string spec_hash;        // provenance of every run
  int max_attempts = 3;
  std::string noun = "series";  // the progress line's word for the items
  bool quiet = false;
  // A run whose inputs were computed before (the same fingerprint: scenario,
  // layup, the materials it uses, its options and preset) takes that run's
  // result instead of running (docs/studies.md "Runs already computed"):
  // "same-version" only from runs of this code version (code_version, the
  // executor's; none when it is unknown or a build with uncommitted changes),
  // "any-version" from any, "off" never.
  std::string reuse = "same-version";
  std::string code_version;
};

// 0: every item reached an end; 1: no item can make progress (printed);
// 130: interrupted by SIGINT or SIGTERM (local runs stopped and queued
// again; cluster jobs left to the next drive).
int drive(db::Store& store, Executor& exec, DrivePlan& plan, const DriveSettings& s, std::ostream& out);

// The program that runs `whipple simulate` (this one).
std::string self_binary();

// Whether a code version names one code: not an unknown one, nor a build
// from a tree with uncommitted changes ("-dirty"), which names none. Only
// such a version's results are reused under "same-version".
bool identifies_code(const std::string& version);

// A completed run of the store with this fingerprint whose result file is
// still there, other than run `self`; of `code_version` under `reuse`
// "same-version" (none when that version names no code), of any version
// under "any-version", none under "off" (docs/studies.md "Runs already
// computed").
std::optional<db::RunRecord> find_reusable(db::Store& store, const std::string& fingerprint,
                                           const std::string& reuse, const std::string& code_version,
                                           std::int64_t self = -1);

// The fingerprint of the inputs a request runs (scenario_fingerprint of its
// scenario with its options), or "" when they do not load (the run then
// fails and says why).
std::string input_fingerprint(const RunRequest& r);

}  // namespace whipple::study
