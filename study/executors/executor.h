#pragma once
// How the orchestrator runs simulations: submit a run, wait for runs to end,
// cancel, and adopt a run an earlier orchestrator started. The local
// executor runs each simulation as its own process (`whipple simulate ...`),
// so a crash of one cannot take the study down; a cluster back end (SLURM:
// submit = sbatch, poll = squeue/sacct, cancel = scancel, adopt = the job id
// stored as the run's handle) fits the same interface.
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "db/store.h"

namespace whipple::study {

struct RunRequest {
  std::int64_t run_id = 0;
  int attempt = 0;                     // 0 for the first try
  std::string run_dir;                 // emptied, then written by the run
  std::string scenario;                // scenario template path
  std::vector<std::string> overrides;  // `key=value` for --set
  int threads = 1;                     // --threads of the run
  double time_limit_s = 0;             // 0: none
  double checkpoint_every_s = 0;       // wall clock between checkpoints; 0: none
};

// The `whipple simulate` command line of a run: a fresh start, or with
// `resume` a continuation from the checkpoint in its directory.
std::vector<std::string> simulate_argv(const std::string& binary, const RunRequest& r, bool resume);

// Whether r's directory holds a checkpoint the run can continue from (whole,
// every checksum right, and written for r's scenario as it is now: its file,
// the materials it uses and its options). Any other is removed, and `why`
// then says what was wrong with it (the run starts again from t = 0).
bool resumable_checkpoint(const RunRequest& r, std::string* why);

struct RunCompletion {
  std::int64_t run_id = 0;
  db::RunEnd end;
};

class Executor {
 public:
  virtual ~Executor() = default;
  virtual std::string name() const = 0;
  virtual int slots() const = 0;                  // runs at the same time
  virtual int in_flight() const = 0;
  // Starts a run; returns its handle (a process id, a job id) for the store.
  virtual std::string submit(const RunRequest& r) = 0;
  // Starts several runs proposed at once; returns their handles in order. A
  // cluster back end submits them as one job array and, when it throws,
  // has started none of them; this default starts them one by one.
  virtual std::vector<std::string> submit_many(const std::vector<RunRequest>& rs) {
    std::vector<std::string> h;
    for (const auto& r : rs) h.push_back(submit(r));
    return h;
  }
  // Runs that ended since the last call, waiting up to timeout_s for one.
  virtual std::vector<RunCompletion> wait(double timeout_s) = 0;
  virtual void cancel(std::int64_t run_id) = 0;
  virtual void cancel_all() = 0;
  // A run left "running" by an earlier orchestrator: true when this executor
  // can follow it to its end (it will come out of wait()); false when it is
  // gone and must be run again.
  virtual bool adopt(const RunRequest& r, const std::string& handle) = 0;
  // True when a handle outlives this process (a cluster job id): the
  // orchestrator then stores it the moment the run is submitted.
  virtual bool durable_handles() const { return false; }
  // The command line of a run, for provenance.
  virtual std::string describe(const RunRequest& r) const = 0;
};

// `whipple simulate` processes on this machine, `jobs` at a time.
std::unique_ptr<Executor> make_local_executor(int jobs, std::string whipple_binary);

// For tests and overhead measurements only: no simulation, the outcome of a
// synthetic ballistic-limit law (docs/studies.md "Testing executor"), written
// as a result.json like a real run. WHIPPLE_FAKE_SECONDS sets the duration of
// a run, WHIPPLE_FAKE_FAIL_ATTEMPTS makes the first N attempts of every run
// fail, WHIPPLE_FAKE_REFINE_GAIN (default 0) scales Ê_max and Î_max by
// (1 + gain) per preset finer than coarse, so resolution checks can move.
std::unique_ptr<Executor> make_fake_executor(int jobs);

// The synthetic law of the fake executor: Ê_max = k V² m′ / H_d and failure
// (P) when Ê_max exceeds the wall's Ê_max,b = 0.71 MJ/m² × f(type) × H_r/16 mm.
// Î_max = c V m′ / H_d: monotone in every input like Ê_max (V once, as
// momentum goes), with c putting Case A's limit at 0.5 kN s/m². At the limit
// Î_max,b = (c/k) Ê_max,b / V, so Î_max,b of a wall depends on the impact
// (Case B and C at 4 km/s: 0.4375 kN s/m²) where Ê_max,b does not. The outcome
// follows Ê_max alone, so in a series of this law both metrics separate;
// overlapping metrics are tested on hand-made runs.
struct FakeLaw {
  static constexpr double k = 0.71e6 * 1.4e-3 / (3500.0 * 3500.0 * 0.011);  // V_b = 3.5 km/s, Case A
  static constexpr double c = 500.0 * 1.4e-3 / (3500.0 * 0.011);            // Î_max,b = 0.5 kN s/m², Case A
  static double e_max(double v, double m, double hd) { return k * v * v * m / hd; }
  static double i_max(double v, double m, double hd) { return c * v * m / hd; }
  static double e_max_b(const std::string& wall_type, double hr);
  // (1 + gain)^n, n = 0, 1, 2 for coarse, default, fine.
  static double refinement(const std::string& resolution, double gain);
};

// The executor cannot do its work (no `sbatch`, a refused submission, an
// unreachable controller): the run is not started, the study stops with
// this message and what the store holds stays true.
class ExecutorError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// SLURM (docs/studies.md "SLURM"): each run is a batch job (several runs
// proposed at once: one job array), `whipple simulate` in a script written
// into the run directory, which must be on a file system the nodes share.
struct SlurmOptions {
  std::string partition, account;      // --partition, --account when not empty
  double time_limit_s = 0;             // --time; 0: the study's run_time_limit, else none
  int max_concurrent = 32;             // jobs queued or running at once (and array %N)
  std::vector<std::string> sbatch_args;  // passed to sbatch as they are
  double poll_seconds = 5;             // squeue interval (WHIPPLE_SLURM_POLL_SECONDS)
  std::string tag;                     // the study's identity in job names (slurm_job_tag)
};
std::unique_ptr<Executor> make_slurm_executor(SlurmOptions opt, std::string whipple_binary);
// local (the default), slurm or fake.
std::unique_ptr<Executor> make_executor(const std::string& kind, int jobs, const std::string& whipple_binary,
                                        const SlurmOptions& slurm);
// Throws ExecutorError when sbatch, squeue or scancel is missing or squeue
// cannot reach the controller; called before anything is written.
void slurm_preflight();
// A short hash of the database file and the study: job names carry it, so
// jobs of another database or study are never taken for this one's.
std::string slurm_job_tag(const std::string& db_path, const std::string& study_name, std::int64_t study_id);
// "2h", "30min", "90 s", "1.5 h", "1d", "1-12:00:00", "HH:MM:SS", "MM" (minutes,
// as sbatch reads a bare number) → seconds; std::invalid_argument otherwise.
double parse_slurm_time(const std::string& text);

struct SlurmJob {
  std::string id;          // "123" or, for an array task, "123_4"
  std::string state;       // SLURM's: PENDING, RUNNING, COMPLETED, CANCELLED, ...
  int exit_code = 0, signal = 0;
  std::string name, comment;
};
// The jobs of this user that squeue knows (all states, array tasks one by
// one), by id; throws ExecutorError when squeue fails.
std::map<std::string, SlurmJob> slurm_queue();
// A job of that list by id; an array task whose whole array was cancelled
// task by task is listed by SLURM as the array's own id ("12", not "12_3").
const SlurmJob* slurm_find(const std::map<std::string, SlurmJob>& queue, const std::string& id);
// scancel the jobs (ids as above); throws ExecutorError when scancel fails.
void slurm_cancel(const std::vector<std::string>& ids);
// The jobs of a study among them, found by the tag and the run ids and
// attempts their comments carry (`whipple TAG r12-a0 r13-a0 ...`, one entry
// per array task).
struct SlurmRunJob {
  std::int64_t run_id = 0;
  int attempt = 0;
  SlurmJob job;
};
std::vector<SlurmRunJob> slurm_jobs_of(const std::map<std::string, SlurmJob>& queue, const std::string& tag);
// True for the states of a job that has ended.
bool slurm_state_final(const std::string& state);

// Reads RUN_DIR/result.json (JSON, read with yaml-cpp) into a run end;
// exit_code is the process's status, or -signal when a signal ended it.
db::RunEnd read_run_result(const std::string& run_dir, int exit_code, bool timed_out,
                           double time_limit_s, double wall_seconds);

std::string this_host();

}  // namespace whipple::study
