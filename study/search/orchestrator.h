#pragma once
// Runs a study to its end: registers it (refusing a changed file under the
// same name), then loops: derive every series' state from its stored runs,
// create and dispatch the runs the searches need, commit each run the moment
// it ends. Killed at any point and started again, it continues where the
// database says it stood; a run left "running" by a dead orchestrator is
// adopted by the executor (a cluster job) or run again (a local process).
#include <iosfwd>
#include <memory>
#include <string>

#include "study/search/db_lock.h"
#include "study/executors/executor.h"
#include "study/input/study_spec.h"

namespace whipple::study {

struct StudyRunOptions {
  std::string db_path = "whipple.db";
  int jobs = 0;             // 0: chosen by with_default_split
  int threads_per_job = 0;  // 0: chosen by with_default_split
  bool new_study = false;  // archive a study of the same name and start afresh
  std::string executor = "local";  // local | slurm | fake (testing only)
  std::string whipple_binary;      // the program whose `simulate` runs the cases
  std::string runs_dir;            // the run directories' root; empty: runs_root(db_path)
  SlurmOptions slurm;              // --executor slurm (its tag is set here)
  bool quiet = false;
  bool converge = false;           // then check every converged series at the next finer preset
  std::string reuse = "same-version";  // same-version | any-version | off (docs/studies.md "Runs already computed")
};

// The refusal of a changed study file (exit status 2, nothing written).
class StudyChangedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Returns 0 when every series reached an end (converged, no limit, done),
// 1 when a series failed, 130 when interrupted (SIGINT / SIGTERM). With
// opt.converge, the resolution checks follow (converge_study) once every
// series has ended; their status joins the study's.
// The machine's cores this process may use.
int usable_cores();
// --jobs and --threads-per-job where the user left them out (0): one job per
// series that can run at once, up to the cores, the rest as threads;
// prints the choice on `out` (unless quiet). SLURM: threads 1 unless given.
StudyRunOptions with_default_split(StudyRunOptions opt, int runs_at_once, int cores, std::ostream* out);

int run_study(const StudySpec& spec, const StudyRunOptions& opt, std::ostream& out);

// The directory that holds the run directories of a database.
std::string runs_root(const std::string& db_path);
// The root of one study's run directories (--runs-dir, else runs_root).
std::string study_runs_root(const StudyRunOptions& opt, const db::StudyRecord& study);
// The executor the options name (local, slurm or fake), for this study.
std::unique_ptr<Executor> executor_for(const StudyRunOptions& opt, const db::StudyRecord& study);
// The code version the executor's runs will record: this program's when it
// runs them itself, "fake" for the testing executor, "" (unknown) for
// another program named by whipple_binary.
std::string executor_code_version(const StudyRunOptions& opt);

// `whipple cancel`: stops the `whipple run` working on the study (SIGTERM;
// one of a SLURM study leaves its jobs, one of local runs stops them), then
// cancels the study's SLURM jobs still queued or running with scancel and
// puts their runs back in the queue, so that `whipple run` resumes the study.
// An empty study name: every current study. Returns the exit status.
int cancel_study(const std::string& db_path, const std::string& study, std::ostream& out);

}  // namespace whipple::study
