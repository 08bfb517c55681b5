#pragma once
// result.json, the run result of docs/design.md: status, steps, particle
// counts, the mass / momentum / energy balance and the performance figures.
// Other components (the debris flux sensor, the outcome classifier, the
// adaptivity counts) add their own keys through SummaryContributor, without
// this file knowing them.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "solver/output/json_writer.h"
#include "solver/simulation.h"

namespace whipple::solver::output {

struct ParticleCounts {
  std::uint64_t initial = 0, final = 0;
  std::uint64_t generated = 0;  // made by particle generation
  std::uint64_t merged = 0;     // removed by merger (two particles -> one counts 1)
  std::uint64_t removed = 0;    // left the domain box
};

class SummaryContributor {
 public:
  virtual ~SummaryContributor() = default;
  // Writes this component's keys into the root object of result.json (call
  // writer.key(...) then a value or a nested object / array).
  virtual void write_json(JsonWriter& writer) const = 0;
  // Adds to the particle counts (generation and merger).
  virtual void add_particle_counts(ParticleCounts&) const {}
};

// Watches the run for what the summary needs and the Simulation does not
// keep: the initial particle count, the wall time (also of a run that threw)
// and the number of particle updates (one particle through one RK4 step).
class RunRecorder : public StepObserver {
 public:
  void on_start(const Simulation& sim) override;
  void on_step(const Simulation& sim) override;
  void on_end(const Simulation& sim) override;
  // A resumed run counts on from the checkpoint: its particle updates and
  // its wall time so far.
  void on_resume(const Simulation& sim) override;
  std::string checkpoint_name() const override { return "recorder"; }
  void checkpoint(checkpoint::Archive& a) override;

  bool started() const { return started_; }
  std::uint64_t initial_particles() const { return initial_particles_; }
  std::uint64_t particle_steps() const { return particle_steps_; }
  // Seconds from on_start to on_end, or to now while the run is going (or
  // has stopped on an exception).
  double wall_seconds() const;

 private:
  bool started_ = false, ended_ = false;
  std::uint64_t initial_particles_ = 0, particle_steps_ = 0;
  double earlier_seconds_ = 0;  // wall time before the checkpoint this run resumed from
  std::chrono::steady_clock::time_point start_, end_;
};

struct RunInfo {
  std::string scenario;
  std::string status = "completed";  // "completed" | "failed"
  std::string message;               // why it failed; empty otherwise
};

// "0.1.0 (git abc123)".
std::string version_string();
// `git describe` of the source tree at configure time (build/generated/git_version.cpp).
const char* git_version();

// Writes the result document.
void write_run_summary(std::ostream& out, const Simulation& sim, const RunRecorder& recorder,
                       const RunInfo& info, const std::vector<const SummaryContributor*>& contributors);

// Writes result.json atomically: a temporary file in the same directory,
// then a rename, so a reader never sees half a file. Throws std::runtime_error.
void write_run_summary_file(const std::filesystem::path& file, const Simulation& sim,
                            const RunRecorder& recorder, const RunInfo& info,
                            const std::vector<const SummaryContributor*>& contributors);

// Temporary file + rename. Throws std::runtime_error.
void write_file_atomically(const std::filesystem::path& file, const std::string& content);

}  // namespace whipple::solver::output
