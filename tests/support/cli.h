#pragma once
// Running the `whipple` program under test (WHIPPLE_BINARY) as a child
// process: its exit status (or -signal) and what it printed.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "support/files.h"

namespace whipple::test_support {

struct CliResult {
  int status = -1;
  std::string out, err;
};

// Starts `whipple args...` with extra environment entries (NAME=VALUE), its
// stdout and stderr into the two files.
inline pid_t spawn_whipple(const std::vector<std::string>& args, const std::filesystem::path& out,
                           const std::filesystem::path& err, const std::vector<std::string>& env = {}) {
  const std::string bin = WHIPPLE_BINARY;
  const pid_t pid = fork();
  if (pid == 0) {
    for (const auto& e : env) putenv(const_cast<char*>(e.c_str()));
    if (!freopen(out.c_str(), "w", stdout) || !freopen(err.c_str(), "w", stderr)) _exit(126);
    std::vector<char*> a{const_cast<char*>(bin.c_str())};
    for (const auto& s : args) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execv(bin.c_str(), a.data());
    _exit(127);
  }
  return pid;
}

// The exit status, or -N when signal N ended it.
inline int wait_status(pid_t pid) {
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
}

// Runs `whipple args...` to its end; its output files go into `scratch`.
inline CliResult run_whipple(const std::filesystem::path& scratch, const std::vector<std::string>& args,
                             const std::vector<std::string>& env = {}) {
  static int n = 0;
  const auto o = scratch / ("out" + std::to_string(++n)), e = scratch / ("err" + std::to_string(n));
  CliResult r;
  r.status = wait_status(spawn_whipple(args, o, e, env));
  r.out = slurp(o);
  r.err = slurp(e);
  return r;
}

}  // namespace whipple::test_support
