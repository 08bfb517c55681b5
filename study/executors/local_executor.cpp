// The local executor: each run is its own `whipple simulate` process, in its
// own process group (so a time limit kills the whole run), tied to the
// orchestrator by PR_SET_PDEATHSIG (so a killed orchestrator leaves no run
// behind to race its own re-run when the study resumes).
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <thread>

#include "study/executors/executor.h"

namespace whipple::study {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

class LocalExecutor final : public Executor {
 public:
  LocalExecutor(int jobs, std::string binary) : jobs_(jobs), binary_(std::move(binary)) {}
  ~LocalExecutor() override { cancel_all(); }

  std::string name() const override { return "local"; }
  int slots() const override { return jobs_; }
  int in_flight() const override { return static_cast<int>(procs_.size()); }

  std::string describe(const RunRequest& r) const override {
    std::string s;
    for (const auto& a : simulate_argv(binary_, r, false)) s += (s.empty() ? "" : " ") + a;
    return s;
  }

  std::string submit(const RunRequest& r) override {
    // A run interrupted with a checkpoint continues from it; otherwise
    // (none, or a damaged one) it starts from t = 0 in an emptied directory.
    std::string why;
    const bool resume = resumable_checkpoint(r, &why);
    if (!why.empty())
      std::fprintf(stderr, "whipple: run %lld: its checkpoint cannot be used (%s); it runs again from t = 0\n",
                   static_cast<long long>(r.run_id), why.c_str());
    std::error_code ec;
    if (!resume) fs::remove_all(r.run_dir, ec);  // a previous attempt's files
    fs::create_directories(r.run_dir, ec);
    if (ec) throw std::runtime_error("cannot create run directory " + r.run_dir + ": " + ec.message());
    const std::vector<std::string> args = simulate_argv(binary_, r, resume);
    std::vector<char*> cargs;
    for (const auto& a : args) cargs.push_back(const_cast<char*>(a.c_str()));
    cargs.push_back(nullptr);
    const std::string log = r.run_dir + "/simulate.log";
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
      setpgid(0, 0);
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (getppid() != parent) _exit(127);  // the orchestrator died before prctl
      // A resumed run adds to the log of its earlier part.
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | (resume ? O_APPEND : O_TRUNC), 0644);
      if (fd >= 0) {
        dup2(fd, 1);
        dup2(fd, 2);
        close(fd);
      }
      const int devnull = open("/dev/null", O_RDONLY);
      if (devnull >= 0) dup2(devnull, 0);
      execv(cargs[0], cargs.data());
      _exit(127);
    }
    setpgid(pid, pid);  // both sides, so a kill of the group never misses
    procs_[r.run_id] = Proc{pid, r, Clock::now(), false, resume};
    return "pid:" + std::to_string(pid);
  }

  bool adopt(const RunRequest&, const std::string&) override {
    // The process of a dead orchestrator died with it (PDEATHSIG).
    return false;
  }

  std::vector<RunCompletion> wait(double timeout_s) override {
    std::vector<RunCompletion> out;
    const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
      for (auto it = procs_.begin(); it != procs_.end();) {
        Proc& p = it->second;
        const double elapsed = std::chrono::duration<double>(Clock::now() - p.start).count();
        if (p.req.time_limit_s > 0 && elapsed > p.req.time_limit_s && !p.timed_out) {
          kill(-p.pid, SIGKILL);
          p.timed_out = true;
        }
        int status = 0;
        const pid_t w = waitpid(p.pid, &status, WNOHANG);
        if (w == p.pid) {
          const int code = WIFEXITED(status) ? WEXITSTATUS(status)
                                             : (WIFSIGNALED(status) ? -WTERMSIG(status) : -1);
          db::RunEnd end = read_run_result(p.req.run_dir, code, p.timed_out, p.req.time_limit_s, elapsed);
          if (p.resumed && code == 2) {
            // simulate refused the checkpoint (another scenario file, say):
            // the next attempt must not meet it again.
            std::error_code ec;
            fs::remove(fs::path(p.req.run_dir) / "checkpoint.bin", ec);
            end.message += " (the run's checkpoint was refused; the next attempt starts from t = 0)";
          }
          out.push_back({it->first, end});
          it = procs_.erase(it);
        } else {
          ++it;
        }
      }
      if (!out.empty() || procs_.empty() || Clock::now() >= until) return out;
      // Runs last seconds to hours: a 2 ms poll costs nothing and keeps the
      // orchestrator's reaction (its overhead per run) far below 50 ms.
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }

  void cancel(std::int64_t run_id) override {
    auto it = procs_.find(run_id);
    if (it == procs_.end()) return;
    kill(-it->second.pid, SIGKILL);
    int status = 0;
    waitpid(it->second.pid, &status, 0);
    procs_.erase(it);
  }
  // SIGTERM first: a run that writes checkpoints writes one and exits
  // (status 3), so the next drive continues it; whatever still runs after
  // the grace time is killed.
  void cancel_all() override {
    for (auto& [id, p] : procs_) kill(-p.pid, SIGTERM);
    const auto until = Clock::now() + std::chrono::seconds(kStopGraceSeconds);
    for (auto& [id, p] : procs_) {
      int status = 0;
      while (waitpid(p.pid, &status, WNOHANG) == 0) {
        if (Clock::now() >= until) {
          kill(-p.pid, SIGKILL);
          waitpid(p.pid, &status, 0);
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    }
    procs_.clear();
  }

 private:
  // Long enough for a fine run to finish its step and write its checkpoint.
  static constexpr int kStopGraceSeconds = 60;
  struct Proc {
    pid_t pid;
    RunRequest req;
    Clock::time_point start;
    bool timed_out;
    bool resumed;
  };
  int jobs_;
  std::string binary_;
  std::map<std::int64_t, Proc> procs_;
};

}  // namespace

std::unique_ptr<Executor> make_local_executor(int jobs, std::string whipple_binary) {
  return std::make_unique<LocalExecutor>(jobs, std::move(whipple_binary));
}

}  // namespace whipple::study
