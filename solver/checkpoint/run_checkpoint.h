#pragma once
// Checkpoint and restart of one simulation (docs/checkpoints.md).
//
// A checkpoint is the whole state of a run at the end of a step: the
// simulation (time, step count, every particle field, the balance), then, in
// the order they watch the run, every observer and the particle adapter that
// has state (the sensor's Ê/Î and flux history, the outcome and end-of-run
// monitors, the time-step history, the VTK frame list, adaptivity's element
// mesh). The model and the settings are not in it: they are rebuilt from the
// scenario, which the header names and fingerprints. Restored into a run
// built the same way, the run continues bit for bit (same thread count).
//
// The file is written atomically (temporary file, fsync, rename, fsync of the
// directory), so a kill at any moment leaves the previous checkpoint or the
// new one, never half of one; only the last one is kept.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "solver/checkpoint/archive.h"
#include "solver/output/run_summary.h"
#include "solver/simulation.h"

namespace whipple::solver::checkpoint {

// Bumped whenever the layout of any section changes. 2: the adaptivity
// section carries the layers' ρ0 and the mass floor's count. 3: the run end's
// samples carry whether the wall is cracked through.
inline constexpr std::uint32_t kFormatVersion = 3;
inline constexpr const char* kFileName = "checkpoint.bin";

struct CheckpointHeader {
  std::uint32_t format = kFormatVersion;
  std::string program;                 // version string of the writer
  std::string scenario_file;           // as given to simulate
  std::vector<std::string> overrides;  // --set options, in order
  std::string fingerprint;             // SHA-256 of the input files' contents and the overrides
  std::int32_t threads = 0;            // OpenMP threads of the run (bit-for-bit needs the same)
  double checkpoint_every = 0;         // s of wall clock between checkpoints
  // The state it holds, for status displays.
  double time = 0;                     // s of simulated time
  std::int64_t step = 0;
  double end_time = 0;                 // s, the run's (hard) end
  std::string written_at;              // UTC, ISO 8601
};

// The bytes of a checkpoint of `sim` (with its observers and adapter).
std::string save_run(CheckpointHeader header, Simulation& sim);
// Restores a checkpoint into `sim`, built from the same scenario with the
// same observers and adapter. Throws CheckpointError (nothing is partly
// restored into a run that is then used: the caller abandons `sim`).
CheckpointHeader restore_run(const std::string& bytes, Simulation& sim);

// Reads the file; throws CheckpointError when it is missing or unreadable.
std::string read_file(const std::filesystem::path& file);
// Only the header (cheap: for status and for finding the scenario).
CheckpointHeader read_header(const std::filesystem::path& file);
// Atomic write with fsync; throws std::runtime_error.
void write_file_durably(const std::filesystem::path& file, const std::string& bytes);
// Removes temporary files a killed writer left in `directory`.
void remove_stale_temporaries(const std::filesystem::path& directory);

// Set by SIGUSR1 or SIGTERM once install_signal_handlers() has run: the
// Checkpointer then writes at the end of the current step and stops the run.
void install_signal_handlers();
bool stop_requested();
void request_stop();  // as the signals do (tests)

// Writes a checkpoint every `every` seconds of wall clock (and when a stop
// is requested, after which the run ends as "checkpointed"). Add it as the
// last observer: it saves what the others made of the step.
class Checkpointer final : public StepObserver, public output::SummaryContributor {
 public:
  Checkpointer(Simulation& sim, std::filesystem::path file, double every, CheckpointHeader header);

  void on_start(const Simulation&) override { last_ = Clock::now(); }
  void on_resume(const Simulation&) override { last_ = Clock::now(); }
  void on_step(const Simulation&) override;
  std::string stop_reason() const override { return stopped_ ? "checkpointed" : std::string(); }
  // result.json "checkpoints": how many were written, their size and write time.
  void write_json(output::JsonWriter& w) const override;

  void write_now();
  int written() const { return written_; }
  double last_write_seconds() const { return last_write_seconds_; }
  std::uint64_t last_bytes() const { return last_bytes_; }
  void set_resumed_from(double time) { resumed_from_ = time; }

 private:
  using Clock = std::chrono::steady_clock;
  Simulation& sim_;
  std::filesystem::path file_;
  double every_;
  CheckpointHeader header_;
  Clock::time_point last_;
  bool stopped_ = false;
  int written_ = 0;
  double last_write_seconds_ = 0, max_write_seconds_ = 0;
  std::uint64_t last_bytes_ = 0;
  double resumed_from_ = -1;
};

}  // namespace whipple::solver::checkpoint
