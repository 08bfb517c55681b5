// The `whipple` command line.
//
// Each subcommand lives in its own files (study/<name>_command.{h,cpp}) and
// is added here by one registration call, `register_<name>(app)`, declared in
// its header. A registration adds a CLI11 subcommand with its options and a
// callback. The callback runs the command and reports its exit status by
// throwing CLI::RuntimeError(status) when the status is not 0; run_cli turns
// that into the process's exit status. Exit statuses, for every command:
//   0 success; 1 a run (or a study) that failed; 2 bad input — the command
//   prints `FILE:LINE:COL: error: MESSAGE` (or `whipple: error: ...`) to
//   stderr and writes nothing.
// A command that throws InputError instead is reported the same way (exit 2).
//
// To add a command: write register_<name>(CLI::App&) in its own file,
// include its header below and add the call to register_commands().
#include "study/cli/cli.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "solver/output/run_summary.h"
#include "study/input/input_error.h"
#include "study/cli/report_command.h"
#include "study/cli/simulate_command.h"
#include "study/cli/study_commands.h"

namespace whipple::study {

namespace {

void register_commands(CLI::App& app) {
  // One line per command, in the order `whipple --help` lists them.
  register_simulate(app);
  register_plan(app);
  register_run(app);
  register_converge(app);
  register_status(app);
  register_predict(app);
  register_cancel(app);
  register_query(app);
  register_report(app);
}

}  // namespace

int run_cli(int argc, char** argv) {
  CLI::App app{"whipple: ballistic limits of rear walls protected by a debris shield.\n"
               "An embedded 2D plane-strain SPH solver for hypervelocity impact, driven by\n"
               "studies that bisect to perforation thresholds. Input formats: docs/input.md."};
  app.require_subcommand(1);
  app.set_version_flag("--version", solver::output::version_string());
  app.footer("Run `whipple COMMAND --help` for the options of a command.");
  register_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help, the version, or the usage error
    if (e.get_name() == "RuntimeError") return code;  // a command's own exit status
    return code == 0 ? 0 : 2;                          // a bad command line is bad input
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.formatted().c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "whipple: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace whipple::study
