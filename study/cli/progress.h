#pragma once
// Progress of one run on stderr. On a terminal: one line, rewritten in place
// (\r) at most a few times per second, with simulated time / end time, steps
// per second and the estimated time left. Elsewhere (a log file, a pipe):
// one line per tenth of the run and one a minute between them. Each line
// ends with the last time step; a log line also says where the solver's time
// went since the line before (the phases of SimulationTimings, in percent),
// so a run that slows down shows which phase grew.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

#include "solver/simulation.h"

namespace whipple::study {

class ProgressObserver : public solver::StepObserver {
 public:
  enum class Mode { Terminal, Lines };
  ProgressObserver(std::FILE* out, Mode mode, double min_interval_seconds = 0.25);

  void on_start(const solver::Simulation& sim) override;
  // A resumed run: rates and the ETA count from where it resumed.
  void on_resume(const solver::Simulation& sim) override;
  void on_step(const solver::Simulation& sim) override;
  void on_end(const solver::Simulation& sim) override;
  // Ends the terminal line (after a run that stopped on an exception).
  void finish();

  // The text of one report, e.g. "t = 2.35 us / 6 us (39%), step 812, 412 steps/s, ETA 9 s";
  // rate and ETA from the state (time0, steps0) where this process began.
  static std::string report(double time, double end_time, long steps, double wall_seconds,
                            double time0 = 0, long steps0 = 0);
  // ", since last: pairs 61%, adapt 20%, ..., 14.2 pairs/particle" for the
  // phases' growth from `before` to `now` as shares of the wall time between
  // them (what no phase times, such as the reorder and removals, is "other"),
  // largest first, shares under 1 % left out; then the pair interactions per
  // particle evaluation over the same stretch.
  static std::string phase_text(const solver::SimulationTimings& before, const solver::SimulationTimings& now,
                                double wall_seconds, double pairs_per_particle);

 private:
  void print(const solver::Simulation& sim, bool force);

  std::FILE* out_;
  Mode mode_;
  double min_interval_;
  std::chrono::steady_clock::time_point start_, last_print_;
  int next_tenth_ = 1;
  double time0_ = 0;
  long steps0_ = 0;
  bool line_open_ = false;
  solver::SimulationTimings timings_at_last_line_;
  double wall_at_last_line_ = 0;
  std::uint64_t pairs_at_last_line_ = 0, evaluations_at_last_line_ = 0;
};

// True when stderr is a terminal.
bool stderr_is_terminal();
}  // namespace whipple::study
