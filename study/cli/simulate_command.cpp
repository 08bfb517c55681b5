#include "study/cli/simulate_command.h"

#include <CLI/CLI.hpp>

#include <memory>
#include <regex>
#include <system_error>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "solver/checkpoint/run_checkpoint.h"
#include "solver/output/run_summary.h"
#include "solver/output/vtk_writer.h"
#include "study/cli/progress.h"
#include "study/input/units.h"

namespace whipple::study {

namespace fs = std::filesystem;

namespace {

// result.json "input": what was run, for provenance, and the fingerprint of
// the inputs, by which a study recognises the same computation again
// (docs/studies.md "Runs already computed").
class InputRecord : public solver::output::SummaryContributor {
 public:
  InputRecord(const LoadedScenario& s, std::vector<std::string> overrides, int threads)
      : file_(s.file), kind_(s.kind), fingerprint_(scenario_fingerprint(s)), overrides_(std::move(overrides)),
        threads_(threads) {}
  void write_json(solver::output::JsonWriter& w) const override {
    w.key("input");
    w.begin_object();
    w.field("scenario_file", file_);
    w.field("kind", kind_);
    w.field("fingerprint", fingerprint_);
    w.key("overrides");
    w.begin_array(true);
    for (const auto& o : overrides_) w.value(o);
    w.end_array();
    w.field("threads", threads_);
    w.end_object();
  }

 private:
  std::string file_, kind_, fingerprint_;
  std::vector<std::string> overrides_;
  int threads_;
};

// Removes what an earlier run into the same directory left, so the new
// frames and index never mix with old ones. Only files this command writes.
void clear_previous_run(const fs::path& out) {
  std::error_code ec;
  fs::remove(out / "result.json", ec);
  fs::remove(out / "particles.pvd", ec);
  const fs::path frames = out / "frames";
  if (!fs::is_directory(frames, ec)) return;
  static const std::regex frame_name(R"(frame_[0-9]{5}\.vtu)");
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(frames, ec))
    if (entry.is_regular_file() && std::regex_match(entry.path().filename().string(), frame_name))
      stale.push_back(entry.path());
  for (const auto& p : stale) fs::remove(p, ec);
}

int threads_in_use() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

}  // namespace

namespace {

// The header a checkpoint of this run carries.
solver::checkpoint::CheckpointHeader header_for(const LoadedScenario& scenario, const RunOptions& options) {
  solver::checkpoint::CheckpointHeader h;
  h.program = solver::output::version_string();
  h.scenario_file = fs::absolute(scenario.file).string();
  h.overrides = options.overrides;
  h.fingerprint = scenario_fingerprint(scenario);
  h.threads = threads_in_use();
  return h;
}

// The run directory: with --resume, the run restored from its checkpoint
// (whole, and of this very scenario); else created and cleared of an earlier
// run. Returns 0, or the exit status 2 after saying why.
int open_run_directory(const fs::path& out, solver::Simulation& sim, const LoadedScenario& scenario,
                       const solver::checkpoint::CheckpointHeader& header,
                       solver::checkpoint::Checkpointer* checkpointer, bool resume, std::FILE* err) {
  namespace ck = solver::checkpoint;
  std::error_code ec;
  if (resume) {
    const fs::path file = out / ck::kFileName;
    try {
      const std::string bytes = ck::read_file(file);
      const ck::CheckpointHeader stored = ck::restore_run(bytes, sim);
      if (!fingerprint_matches(stored.fingerprint, scenario))
        throw ck::CheckpointError(
            "it was written for another scenario (the scenario file, a material the run uses or the "
            "--set options have changed since; its scenario: " + stored.scenario_file + ")");
      if (stored.threads != header.threads)
        std::fprintf(err,
                     "whipple: note: the checkpoint was written with %d threads, this run has %d: "
                     "the result can differ from an uninterrupted run in rounding\n",
                     stored.threads, header.threads);
      checkpointer->set_resumed_from(sim.time());
    } catch (const ck::CheckpointError& e) {
      std::fprintf(err, "whipple: error: %s: %s\n", file.string().c_str(), e.what());
      return 2;
    }
    ck::remove_stale_temporaries(out);
    fs::remove(out / "result.json", ec);
  } else {
    fs::create_directories(out, ec);
    if (ec) {
      std::fprintf(err, "whipple: error: --out %s: cannot create the directory: %s\n",
                   out.string().c_str(), ec.message().c_str());
      return 2;
    }
    clear_previous_run(out);
  }
  return 0;
}

// Runs to the end; a failure (non-finite state, the step limit, any error)
// goes into info. Returns 0, or 1 for a failed run.
int run_to_end(solver::Simulation& sim, const LoadedScenario& scenario, solver::output::RunInfo& info) {
  int status = 0;
  try {
    sim.run();
    const double end = scenario.spec.settings.end_time;
    if (sim.end_reason() == "max_steps") {
      info.status = "failed";
      info.message = "stopped at the step limit (time.max_steps = " +
                     std::to_string(scenario.spec.settings.max_steps) + ") at t = " +
                     format_sim_time(sim.time()) + " of " + format_sim_time(end);
      status = 1;
    }
  } catch (const solver::NonFiniteStateError& e) {
    info.status = "failed";
    info.message = e.what();
    status = 1;
  } catch (const std::exception& e) {
    info.status = "failed";
    info.message = std::string("the run stopped: ") + e.what();
    status = 1;
  }
  return status;
}

}  // namespace

int simulate_loaded(const LoadedScenario& scenario, const fs::path& out, const RunOptions& options) {
  namespace ck = solver::checkpoint;
  std::FILE* err = options.err;
  // --- everything that can be wrong with the input, before touching `out` ---
  std::unique_ptr<solver::Simulation> sim;
  RunExtras extras;
  try {
    solver::BuiltScenario built = build_loaded_scenario(scenario);
    sim = std::make_unique<solver::Simulation>(std::move(built.model), std::move(built.particles),
                                               scenario.spec.settings);
    for (const auto& make : scenario.extras) {
      try {
        make(*sim, extras);
      } catch (const std::invalid_argument& e) {
        throw scenario.position.error(e.what());
      }
    }
  } catch (const InputError& e) {
    std::fprintf(err, "%s\n", e.formatted().c_str());
    return 2;
  }
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
    std::fprintf(err, "whipple: error: --out %s: exists and is not a directory\n", out.string().c_str());
    return 2;
  }

#ifdef _OPENMP
  if (options.threads > 0) omp_set_num_threads(options.threads);
#endif

  // --- the observers, in a fixed order (a checkpoint lists them so) ---
  solver::output::RunRecorder recorder;
  solver::output::VtkWriter vtk(out, scenario.output_every);
  std::unique_ptr<ProgressObserver> progress;
  std::unique_ptr<ck::Checkpointer> checkpointer;
  sim->add_observer(&recorder);  // first: its clock starts before anything else runs
  for (const auto& o : extras.observers) sim->add_observer(o.get());
  sim->add_observer(&vtk);
  if (options.progress) {
    progress = std::make_unique<ProgressObserver>(
        err, stderr_is_terminal() ? ProgressObserver::Mode::Terminal : ProgressObserver::Mode::Lines);
    sim->add_observer(progress.get());
  }
  if (extras.adapter) sim->set_adapter(extras.adapter.get());
  const ck::CheckpointHeader header = header_for(scenario, options);
  if (options.checkpoint_every > 0 || options.resume) {
    checkpointer = std::make_unique<ck::Checkpointer>(*sim, out / ck::kFileName,
                                                      options.checkpoint_every, header);
    sim->add_observer(checkpointer.get());  // last: it saves what the others made of the step
  }

  // --- resume: the checkpoint must be whole and of this very scenario ---
  if (const int bad = open_run_directory(out, *sim, scenario, header, checkpointer.get(), options.resume, err))
    return bad;
  if (checkpointer) ck::install_signal_handlers();

  InputRecord input(scenario, options.overrides, threads_in_use());
  std::vector<const solver::output::SummaryContributor*> contributors{&input};
  for (const auto& c : extras.contributors) contributors.push_back(c.get());
  if (checkpointer) contributors.push_back(checkpointer.get());

  // --- the run ---
  solver::output::RunInfo info;
  info.scenario = scenario.spec.name;
  const int status = run_to_end(*sim, scenario, info);
  if (progress) progress->finish();
  if (status == 0 && sim->end_reason() == "checkpointed") {
    // Not finished: no result, the checkpoint stays for --resume.
    std::fprintf(err,
                 "whipple: stopped by a signal at t = %s, checkpoint written; continue with "
                 "`whipple simulate --resume %s`\n",
                 format_sim_time(sim->time()).c_str(), out.string().c_str());
    return kExitCheckpointed;
  }
  if (status != 0) std::fprintf(err, "whipple: run failed: %s\n", info.message.c_str());

  try {
    solver::output::write_run_summary_file(out / "result.json", *sim, recorder, info, contributors);
  } catch (const std::exception& e) {
    std::fprintf(err, "whipple: error: %s\n", e.what());
    return 1;
  }
  ck::remove_stale_temporaries(out);
  if (status == 0) {
    // The run has its result: a checkpoint of it would only be resumed by mistake.
    fs::remove(out / ck::kFileName, ec);
  } else if (checkpointer && fs::exists(out / ck::kFileName, ec)) {
    // A failed run keeps its last checkpoint: the hours before it are not
    // lost, and `--resume` reproduces the failure from there.
    std::fprintf(err, "whipple: the last checkpoint is kept; `whipple simulate --resume %s` runs again from it\n",
                 out.string().c_str());
  }
  return status;
}

int run_simulate(const SimulateOptions& options, std::FILE* err) {
  namespace ck = solver::checkpoint;
  RunOptions run;
  run.progress = !options.quiet;
  run.threads = options.threads;
  run.err = err;
  run.overrides = options.overrides;
  std::string scenario_file = options.scenario;
  fs::path out = options.out;
  if (!options.checkpoint_every.empty()) {
    try {
      run.checkpoint_every = units::parse_quantity(options.checkpoint_every, units::kinds::time);
    } catch (const std::exception& e) {
      std::fprintf(err, "whipple: error: --checkpoint-every %s: %s\n", options.checkpoint_every.c_str(),
                   e.what());
      return 2;
    }
    if (!(run.checkpoint_every > 0)) {
      std::fprintf(err, "whipple: error: --checkpoint-every %s: expected a positive duration such as "
                        "`10 min`\n", options.checkpoint_every.c_str());
      return 2;
    }
  }
  if (!options.resume.empty()) {
    // The checkpoint names its scenario and options; a scenario given here
    // must be the same one (checked by fingerprint).
    out = options.resume;
    if (!options.overrides.empty()) {
      std::fprintf(err, "whipple: error: --set cannot be combined with --resume: the checkpoint "
                        "fixes the scenario and its options\n");
      return 2;
    }
    if (!options.out.empty() && fs::path(options.out) != out) {
      std::fprintf(err, "whipple: error: --resume continues in its own directory; leave --out out\n");
      return 2;
    }
    try {
      const ck::CheckpointHeader h = ck::read_header(out / ck::kFileName);
      if (scenario_file.empty()) scenario_file = h.scenario_file;
      run.overrides = h.overrides;
      if (run.checkpoint_every == 0) run.checkpoint_every = h.checkpoint_every;
    } catch (const ck::CheckpointError& e) {
      std::fprintf(err, "whipple: error: %s: %s\n", (out / ck::kFileName).string().c_str(), e.what());
      return 2;
    }
    run.resume = true;
  } else if (scenario_file.empty() || (out.empty() && !options.print_fingerprint)) {
    std::fprintf(err, "whipple: error: simulate needs a SCENARIO and --out DIR (or --resume DIR)\n");
    return 2;
  }
  LoadedScenario scenario;
  try {
    scenario = load_scenario(scenario_file, run.overrides);
  } catch (const InputError& e) {
    std::fprintf(err, "%s\n", e.formatted().c_str());
    return 2;
  }
  if (options.print_fingerprint) {
    std::printf("%s\n", scenario_fingerprint(scenario).c_str());
    return 0;
  }
  return simulate_loaded(scenario, out, run);
}

void register_simulate(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Run one scenario: VTK frames (frames/*.vtu, particles.pvd) and result.json into --out.");
  cmd->add_option("scenario", options->scenario,
                  "Scenario file (YAML; docs/input.md). With --resume: optional, and it must be the "
                  "checkpoint's own")
      ->type_name("SCENARIO.yaml");
  cmd->add_option("--out,-o", options->out,
                  "Output directory. Created after the input has been checked; files of an earlier "
                  "run in it (result.json, particles.pvd, frames/frame_NNNNN.vtu, checkpoint.bin) "
                  "are replaced")
      ->type_name("DIR");
  cmd->add_option("--checkpoint-every", options->checkpoint_every,
                  "Write DIR/checkpoint.bin every DURATION of wall clock (e.g. `10 min`), and on "
                  "SIGTERM or SIGUSR1 (then stop with exit status 3). It is removed once the run "
                  "has completed, and kept when it fails (docs/checkpoints.md)")
      ->type_name("DURATION");
  cmd->add_option("--resume", options->resume,
                  "Continue the run in DIR from its checkpoint (same scenario, options and "
                  "checkpoint interval; the scenario files and the materials the run uses must be unchanged)")
      ->type_name("DIR");
  cmd->add_option("--set", options->overrides,
                  "Override one value of the scenario before it is checked: a dotted path into its "
                  "main mapping and a YAML value, e.g. --set time.end=4us, "
                  "--set 'bodies.projectile.velocity=[0 m/s, -3 km/s]', --set bodies.1.x=[-10mm,10mm]. "
                  "Repeatable")
      ->type_name("KEY=VALUE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--threads,-j", options->threads, "OpenMP threads (default: OpenMP's choice)")
      ->check(CLI::NonNegativeNumber)
      ->type_name("N");
  cmd->add_flag("--quiet,-q", options->quiet, "No progress display (errors are still printed)");
  cmd->add_flag("--fingerprint", options->print_fingerprint,
                "Print the fingerprint of the run's inputs (the scenario and layup files, the materials "
                "it uses, the --set options; docs/checkpoints.md) and exit without running: two runs "
                "with the same fingerprint are the same computation");
  cmd->footer(
      "Exit status: 0 the run completed; 1 the run failed (non-finite state, step limit; "
      "result.json has \"status\": \"failed\" and the reason, frames written so far are kept); "
      "2 bad input (FILE:LINE:COL: error: ... on stderr, nothing written) or an unusable "
      "checkpoint; 3 stopped by a signal after writing a checkpoint.");
  cmd->callback([options]() {
    const int status = run_simulate(*options);
    if (status != 0) throw CLI::RuntimeError(status);
  });
}

}  // namespace whipple::study
