#pragma once
// `whipple simulate SCENARIO.yaml --out DIR [--set key=value]... [--threads N] [--quiet]
//                  [--checkpoint-every DURATION]`
// `whipple simulate --resume DIR`
// (docs/design.md "Contracts", docs/checkpoints.md): validate everything,
// then create DIR, run with the VTK writer and a progress display, and write
// DIR/result.json. With checkpoints, DIR/checkpoint.bin holds the last one
// until the run has its result; --resume continues from it.
// Exit status 0: completed; 1: the run failed (result.json says why);
// 2: bad input or an unusable checkpoint, nothing written; 3: stopped by
// SIGTERM or SIGUSR1 after writing a checkpoint (resume to continue).
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "study/input/scenario_io.h"

namespace CLI {
class App;
}

namespace whipple::study {

struct SimulateOptions {
  std::string scenario;                // the scenario file
  std::string out;                     // the output directory
  std::vector<std::string> overrides;  // --set key=value
  int threads = 0;                     // 0: OpenMP's default
  bool quiet = false;
  std::string checkpoint_every;        // a duration with its unit; empty: none (or the checkpoint's)
  std::string resume;                  // a run directory with a checkpoint
  bool print_fingerprint = false;      // --fingerprint: print the inputs' fingerprint, run nothing
};

// Exit status of a run stopped by a signal after writing its checkpoint.
inline constexpr int kExitCheckpointed = 3;

// Adds the `simulate` subcommand to the CLI.
void register_simulate(CLI::App& app);

// Runs the command; returns its exit status. Diagnostics go to `err`.
int run_simulate(const SimulateOptions& options, std::FILE* err = stderr);

struct RunOptions {
  bool progress = true;        // false: nothing on `err` but errors
  int threads = 0;             // 0: leave OpenMP's setting
  std::FILE* err = stderr;
  // Recorded in result.json ("input").
  std::vector<std::string> overrides;
  double checkpoint_every = 0;  // s of wall clock; 0: no periodic checkpoint
  bool resume = false;          // continue from out/checkpoint.bin
};

// Runs a loaded scenario into `out` (the orchestrator's in-process entry).
// Everything is checked before `out` is created or touched; returns the exit
// status of `whipple simulate` (0, 1 or 2).
int simulate_loaded(const LoadedScenario& scenario, const std::filesystem::path& out,
                    const RunOptions& options);

}  // namespace whipple::study
