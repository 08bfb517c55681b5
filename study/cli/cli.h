#pragma once
namespace whipple::study {
// Parses the command line and runs the chosen subcommand; returns the exit
// status (0 success, 2 bad input, 1 a run that failed).
int run_cli(int argc, char** argv);
}  // namespace whipple::study
