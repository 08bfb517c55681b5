// The SLURM executor: each run is a batch job that runs `whipple simulate`
// (the local executor's command line) from a script written into the run
// directory; several runs proposed at once go as one job array. The
// orchestrator stays the only writer of the database: jobs only write their
// run directories (on the shared file system), and their ends are learnt by
// polling squeue (all states, so finished jobs are seen while slurmctld
// keeps them, MinJobAge), then sacct (slurmdbd, or the job completion file
// with --completion), then the run's own result.json.
#include <fcntl.h>
#include <poll.h>
#include <pwd.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "study/executors/executor.h"

namespace whipple::study {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

struct CmdResult {
  bool started = false;   // false: the program was not found or could not run
  bool timed_out = false;
  int status = -1;        // exit status, or -signal
  std::string out, err;
};

// Runs a program (no shell) and collects its output. Its own process group,
// so a Ctrl-C meant for the orchestrator never kills an sbatch halfway (the
// orchestrator then could not know whether the job was submitted).
CmdResult run_command(const std::vector<std::string>& argv, double timeout_s = 120) {
  CmdResult r;
  int out_pipe[2], err_pipe[2], exec_pipe[2];
  if (pipe(out_pipe) != 0) return r;
  if (pipe(err_pipe) != 0) {
    close(out_pipe[0]);
    close(out_pipe[1]);
    return r;
  }
  if (pipe2(exec_pipe, O_CLOEXEC) != 0) {
    for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) close(fd);
    return r;
  }
  std::vector<char*> cargs;
  for (const auto& a : argv) cargs.push_back(const_cast<char*>(a.c_str()));
  cargs.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) {
    for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1], exec_pipe[0], exec_pipe[1]}) close(fd);
    return r;
  }
  if (pid == 0) {
    setpgid(0, 0);
    dup2(out_pipe[1], 1);
    dup2(err_pipe[1], 2);
    const int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, 0);
    for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1], exec_pipe[0]}) close(fd);
    execvp(cargs[0], cargs.data());
    const int e = errno;
    if (write(exec_pipe[1], &e, sizeof e) < 0) {
    }
    _exit(127);
  }
  close(out_pipe[1]);
  close(err_pipe[1]);
  close(exec_pipe[1]);
  int exec_errno = 0;
  const bool exec_failed = read(exec_pipe[0], &exec_errno, sizeof exec_errno) == sizeof exec_errno;
  close(exec_pipe[0]);
  r.started = !exec_failed;
  const Clock::time_point until =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  int open_fds = 2;
  char buf[4096];
  while (open_fds > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now()).count();
    if (left <= 0) {
      kill(-pid, SIGKILL);
      r.timed_out = true;
      break;
    }
    const int n = ::poll(fds, 2, static_cast<int>(std::min<long long>(left, 1000)));
    if (n < 0 && errno != EINTR) break;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t k = read(fds[i].fd, buf, sizeof buf);
      if (k > 0) {
        (i == 0 ? r.out : r.err).append(buf, static_cast<std::size_t>(k));
      } else if (k == 0 || errno != EINTR) {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  for (auto& f : fds)
    if (f.fd >= 0) close(f.fd);
  int st = 0;
  while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : (WIFSIGNALED(st) ? -WTERMSIG(st) : -1);
  if (exec_failed) r.err = std::string("cannot run `") + argv[0] + "`: " + std::strerror(exec_errno);
  return r;
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '\n')) ++i;
  return s.substr(i);
}

// The first line or so of a command's complaint, for an error message.
std::string complaint(const CmdResult& r) {
  std::string e = trim(r.err.empty() ? r.out : r.err);
  if (e.size() > 600) e = e.substr(0, 600) + "…";
  if (r.timed_out) return "no answer within the time out" + (e.empty() ? std::string() : ": " + e);
  if (e.empty()) return "exit status " + std::to_string(r.status);
  return e;
}

bool on_path(const std::string& prog) {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "/usr/bin:/bin");
  std::string d;
  while (std::getline(ss, d, ':')) {
    if (d.empty()) d = ".";
    if (access((fs::path(d) / prog).c_str(), X_OK) == 0) return true;
  }
  return false;
}

std::string user_name() {
  if (const passwd* pw = getpwuid(getuid())) return pw->pw_name;
  return std::to_string(getuid());
}

// A single-quoted word for bash.
std::string shell_quote(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

// "3:0" (exit code : signal) → the two numbers.
std::pair<int, int> parse_exit_pair(const std::string& s) {
  const auto colon = s.find(':');
  if (colon == std::string::npos) return {std::atoi(s.c_str()), 0};
  return {std::atoi(s.substr(0, colon).c_str()), std::atoi(s.substr(colon + 1).c_str())};
}

std::string first_word(const std::string& s) {
  const auto sp = s.find(' ');
  return sp == std::string::npos ? s : s.substr(0, sp);
}

// sacct for jobs squeue no longer knows: slurmdbd first; without it
// ("accounting storage is disabled") the job completion file (--completion,
// JobCompType=jobcomp/filetxt), which knows plain job ids only.
std::map<std::string, SlurmJob> sacct_jobs(const std::vector<std::string>& ids) {
  std::map<std::string, SlurmJob> out;
  if (ids.empty() || !on_path("sacct")) return out;
  std::string list;
  for (const auto& id : ids) list += (list.empty() ? "" : ",") + id;
  for (const bool completion : {false, true}) {
    std::vector<std::string> argv = {"sacct", "-n", "-P", "-o", "JobID,State,ExitCode", "-j", list};
    if (completion) argv.insert(argv.begin() + 1, "--completion");
    else argv.insert(argv.begin() + 1, "-X");
    const CmdResult r = run_command(argv, 60);
    if (!r.started || r.status != 0) continue;
    std::istringstream lines(r.out);
    std::string line;
    while (std::getline(lines, line)) {
      const auto f = split(trim(line), '|');
      if (f.size() < 3 || f[0].empty()) continue;
      SlurmJob j;
      j.id = f[0];
      j.state = first_word(f[1]);  // "CANCELLED by 0"
      std::tie(j.exit_code, j.signal) = parse_exit_pair(f[2]);
      out[j.id] = j;
    }
    if (!out.empty()) break;
  }
  return out;
}

double env_number(const char* name, double fallback) {
  const char* s = std::getenv(name);
  if (!s || !*s) return fallback;
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  return end && *end == 0 && v > 0 ? v : fallback;
}

class SlurmExecutor final : public Executor {
 public:
  SlurmExecutor(SlurmOptions o, std::string binary) : opt_(std::move(o)), binary_(std::move(binary)) {
    opt_.poll_seconds = env_number("WHIPPLE_SLURM_POLL_SECONDS", opt_.poll_seconds);
    give_up_s_ = env_number("WHIPPLE_SLURM_GIVE_UP_SECONDS", 600);
  }
  // Jobs outlive the orchestrator: nothing is cancelled here.
  ~SlurmExecutor() override = default;

  std::string name() const override { return "slurm"; }
  int slots() const override { return opt_.max_concurrent; }
  int in_flight() const override { return static_cast<int>(jobs_.size()); }
  bool durable_handles() const override { return true; }

  std::string describe(const RunRequest& r) const override {
    std::string s;
    for (const auto& a : simulate_argv(binary_, r, false)) s += (s.empty() ? "" : " ") + a;
    return s;
  }

  std::string submit(const RunRequest& r) override { return submit_many({r}).at(0); }

  std::vector<std::string> submit_many(const std::vector<RunRequest>& rs) override {
    if (rs.empty()) return {};
    for (const auto& r : rs) write_job_script(r);
    std::string comment = "whipple " + opt_.tag;
    for (const auto& r : rs) comment += " " + run_word(r);
    const bool array = rs.size() > 1;
    const std::string name = array ? "whipple-" + opt_.tag + "-array-r" + std::to_string(rs.front().run_id)
                                   : "whipple-" + opt_.tag + "-" + run_word(rs.front());
    // Runs that write checkpoints may go back into the queue (their script
    // requeues them after the time-limit warning); others never run twice.
    const bool checkpoints = rs.front().checkpoint_every_s > 0;
    std::vector<std::string> argv = {"sbatch", "--parsable", checkpoints ? "--requeue" : "--no-requeue",
                                     "--nodes=1", "--ntasks=1",
                                     "--cpus-per-task=" + std::to_string(std::max(1, rs.front().threads)),
                                     "--job-name=" + name, "--comment=" + comment};
    if (!opt_.partition.empty()) argv.push_back("--partition=" + opt_.partition);
    if (!opt_.account.empty()) argv.push_back("--account=" + opt_.account);
    const double limit = opt_.time_limit_s > 0 ? opt_.time_limit_s : rs.front().time_limit_s;
    if (limit > 0) {
      const long long minutes = std::max(1LL, static_cast<long long>(std::ceil(limit / 60)));
      argv.push_back("--time=" + std::to_string(minutes));
      // The warning before the limit, to the batch shell: a quarter of the
      // limit, at most 5 minutes (SLURM sends it up to a minute early).
      if (checkpoints)
        argv.push_back("--signal=B:USR1@" + std::to_string(std::min(300LL, std::max(10LL, minutes * 15))));
    }
    std::string script;
    if (!array) {
      argv.push_back("--chdir=" + rs.front().run_dir);
      argv.push_back("--output=" + rs.front().run_dir + "/slurm-%j.out");
      script = rs.front().run_dir + "/job.sh";
    } else {
      // One array: task i runs the i-th run's script. The script's text goes
      // to the controller at submission, so its file is only a record.
      const fs::path dir = fs::path(rs.front().run_dir).parent_path().parent_path() / "slurm";
      std::error_code ec;
      fs::create_directories(dir, ec);
      if (ec) throw ExecutorError("cannot create " + dir.string() + ": " + ec.message());
      script = (dir / ("array-r" + std::to_string(rs.front().run_id) + "-a" +
                       std::to_string(rs.front().attempt) + ".sh")).string();
      std::ofstream s(script);
      s << "#!/bin/bash\n# " << rs.size() << " whipple runs as one job array: task i runs the i-th script.\n"
        << "case \"$SLURM_ARRAY_TASK_ID\" in\n";
      for (std::size_t i = 0; i < rs.size(); ++i)
        s << "  " << i << ") exec /bin/bash " << shell_quote(rs[i].run_dir + "/job.sh") << " ;;\n";
      s << "esac\necho \"no run for array task $SLURM_ARRAY_TASK_ID\" >&2\nexit 2\n";
      if (!s.flush()) throw ExecutorError("cannot write " + script);
      argv.push_back("--array=0-" + std::to_string(rs.size() - 1) + "%" + std::to_string(opt_.max_concurrent));
      argv.push_back("--chdir=" + dir.string());
      argv.push_back("--output=" + (dir / "%A_%a.out").string());
    }
    for (const auto& a : opt_.sbatch_args) argv.push_back(a);
    argv.push_back(script);

    const CmdResult r = run_command(argv, 120);
    std::string job;
    if (r.started && r.status == 0) {
      job = trim(r.out);
      job = job.substr(0, job.find(';'));  // "123;cluster"
      if (job.empty() || job.find_first_not_of("0123456789") != std::string::npos)
        throw ExecutorError("sbatch answered `" + trim(r.out) + "`, not a job id");
    } else if (r.started && (r.timed_out || r.status < 0)) {
      // No answer: the job may exist all the same. Find it by its comment,
      // so that it is followed rather than submitted a second time.
      try {
        for (const auto& [id, j] : slurm_queue())
          if (j.comment == comment) job = id.substr(0, id.find('_'));
      } catch (const ExecutorError&) {
      }
      if (job.empty()) throw ExecutorError("sbatch did not answer (" + complaint(r) + "); nothing was submitted");
    } else if (!r.started) {
      throw ExecutorError("cannot run sbatch: " + complaint(r) +
                          ". --executor slurm needs SLURM's client commands (sbatch, squeue, scancel) on PATH");
    } else {
      throw ExecutorError("sbatch refused the submission: " + complaint(r));
    }
    std::vector<std::string> handles;
    const auto now = Clock::now();
    for (std::size_t i = 0; i < rs.size(); ++i) {
      const std::string id = array ? job + "_" + std::to_string(i) : job;
      jobs_[rs[i].run_id] = Job{id, rs[i], now, "PENDING", {}};
      handles.push_back("slurm:" + id);
    }
    next_poll_ = std::min(next_poll_, now + std::chrono::milliseconds(500));
    return handles;
  }

  bool adopt(const RunRequest& r, const std::string& handle) override {
    std::string id;
    if (handle.rfind("slurm:", 0) == 0) {
      id = handle.substr(6);
    } else if (handle.empty()) {
      // Left between sbatch and the store's commit: the job, if any, is
      // found by the run id and attempt its comment carries.
      if (!lookup_) {
        lookup_.emplace();
        for (const auto& j : slurm_jobs_of(slurm_queue(), opt_.tag)) (*lookup_)[{j.run_id, j.attempt}] = j.job.id;
      }
      const auto it = lookup_->find({r.run_id, r.attempt});
      if (it == lookup_->end()) return false;
      id = it->second;
      adopted_handles_[r.run_id] = "slurm:" + id;
    } else {
      return false;  // a local process of an earlier orchestrator: gone
    }
    jobs_[r.run_id] = Job{id, r, Clock::now(), "", {}};
    next_poll_ = Clock::now();
    return true;
  }

  std::vector<RunCompletion> wait(double timeout_s) override {
    std::vector<RunCompletion> out;
    if (jobs_.empty()) return out;
    const Clock::time_point until =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
    for (;;) {
      if (Clock::now() >= next_poll_) {
        poll_once(out);
        next_poll_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(opt_.poll_seconds));
      }
      if (!out.empty() || jobs_.empty() || Clock::now() >= until) return out;
      std::this_thread::sleep_until(std::min(until, next_poll_));
    }
  }

  void cancel(std::int64_t run_id) override {
    auto it = jobs_.find(run_id);
    if (it == jobs_.end()) return;
    slurm_cancel({it->second.id});
    jobs_.erase(it);
  }
  void cancel_all() override {
    std::vector<std::string> ids;
    for (const auto& [id, j] : jobs_) ids.push_back(j.id);
    if (!ids.empty()) slurm_cancel(ids);
    jobs_.clear();
  }

 private:
  struct Job {
    std::string id;
    RunRequest req;
    Clock::time_point submitted;
    std::string state;
    std::optional<Clock::time_point> completed_seen;  // COMPLETED, result.json not yet visible
  };

  static std::string run_word(const RunRequest& r) {
    return "r" + std::to_string(r.run_id) + "-a" + std::to_string(r.attempt);
  }

  void write_job_script(const RunRequest& r) const {
    // A checkpoint of an earlier attempt stays (the run continues from it);
    // without one, or with a damaged one, the directory starts empty.
    std::string why;
    const bool resume = resumable_checkpoint(r, &why);
    if (!why.empty())
      std::cerr << "whipple: run " << r.run_id << ": its checkpoint cannot be used (" << why
                << "); it runs again from t = 0\n";
    std::error_code ec;
    if (!resume) fs::remove_all(r.run_dir, ec);  // a previous attempt's files
    fs::create_directories(r.run_dir, ec);
    if (ec) throw ExecutorError("cannot create run directory " + r.run_dir + ": " + ec.message());
    auto command = [&](bool from_checkpoint) {
      std::string c;
      for (const auto& a : simulate_argv(binary_, r, from_checkpoint)) c += " " + shell_quote(a);
      return c;
    };
    const std::string path = r.run_dir + "/job.sh";
    std::ofstream s(path);
    s << "#!/bin/bash\n"
      << "# whipple run " << r.run_id << ", attempt " << r.attempt + 1 << ": written by `whipple run --executor slurm`.\n"
      << "cd " << shell_quote(r.run_dir) << " || exit 2\n";
    if (r.checkpoint_every_s <= 0) {
      s << "exec" << command(false) << " > simulate.log 2>&1\n";
    } else {
      // With a checkpoint here (a requeued job, a later attempt) the run
      // continues from it. SLURM's warning before the time limit
      // (--signal=B:USR1) makes the run write a checkpoint and stop (exit
      // status 3), and the job goes back into the queue to continue; SIGTERM
      // (scancel) writes one without the requeue.
      s << "if [ -f checkpoint.bin ]; then set --" << command(true) << "\n"
        << "else set --" << command(false) << "\nfi\n"
        << "\"$@\" >> simulate.log 2>&1 &\n"
        << "run=$!\nrequeue=\n"
        << "trap 'requeue=1; kill -USR1 $run 2>/dev/null' USR1\n"
        << "trap 'kill -TERM $run 2>/dev/null' TERM\n"
        << "wait $run; rc=$?\n"
        << "while kill -0 $run 2>/dev/null; do wait $run; rc=$?; done\n"
        << "echo \"whipple: job.sh: simulate ended with status $rc\" >&2\n"
        << "if [ -n \"$requeue\" ] && [ -f checkpoint.bin ] && [ ! -f result.json ]; then\n"
        << "  echo \"whipple: requeued after a checkpoint at the time-limit warning\" >> simulate.log\n"
        << "  job=$SLURM_JOB_ID\n"
        << "  [ -n \"$SLURM_ARRAY_JOB_ID\" ] && job=${SLURM_ARRAY_JOB_ID}_$SLURM_ARRAY_TASK_ID\n"
        << "  scontrol requeue \"$job\" && exit 0\n"
        << "fi\n"
        << "# A trap that interrupted the last wait leaves its own status: the result decides.\n"
        << "if [ $rc -gt 128 ] && [ -f result.json ]; then\n"
        << "  grep -q '\"status\": \"completed\"' result.json && rc=0 || rc=1\nfi\n"
        << "exit $rc\n";
    }
    if (!s.flush()) throw ExecutorError("cannot write " + path);
    s.close();
    fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                    fs::perm_options::add, ec);
  }

  void poll_once(std::vector<RunCompletion>& out) {
    std::map<std::string, SlurmJob> q;
    try {
      q = slurm_queue();
      failing_since_.reset();
    } catch (const ExecutorError& e) {
      // A controller that does not answer for a while (a restart, a
      // failover) is normal; for longer than the give-up time it is an error.
      if (!failing_since_) {
        failing_since_ = Clock::now();
        std::cerr << "whipple: warning: " << e.what() << "; retrying\n";
      }
      const double for_s = std::chrono::duration<double>(Clock::now() - *failing_since_).count();
      if (for_s > give_up_s_)
        throw ExecutorError(std::string(e.what()) + " for " + std::to_string(static_cast<int>(for_s)) +
                            " s; the jobs keep their ids in the store: run the same command again to follow them");
      return;
    }
    std::vector<std::string> missing;
    for (auto& [run_id, j] : jobs_) {
      if (const SlurmJob* f = slurm_find(q, j.id)) j.state = f->state;
      else missing.push_back(j.id);
    }
    std::map<std::string, SlurmJob> acct = sacct_jobs(missing);
    for (auto it = jobs_.begin(); it != jobs_.end();) {
      Job& j = it->second;
      const SlurmJob* s = slurm_find(q, j.id);
      if (!s) s = slurm_find(acct, j.id);
      std::optional<db::RunEnd> end;
      if (s && slurm_state_final(s->state)) end = ending(j, *s);
      else if (!s) end = vanished(j);
      if (end) {
        const auto h = adopted_handles_.find(it->first);
        if (h != adopted_handles_.end()) {
          end->executor_handle = h->second;
          adopted_handles_.erase(h);
        }
        out.push_back({it->first, *end});
        it = jobs_.erase(it);
      } else {
        ++it;
      }
    }
  }

  double elapsed(const Job& j) const { return std::chrono::duration<double>(Clock::now() - j.submitted).count(); }

  // A job that has ended, by SLURM's state and exit code.
  std::optional<db::RunEnd> ending(Job& j, const SlurmJob& s) {
    const std::string code = std::to_string(s.exit_code) + ":" + std::to_string(s.signal);
    const int status = s.signal ? -s.signal : s.exit_code;
    if (s.state == "COMPLETED") {
      db::RunEnd e = read_run_result(j.req.run_dir, 0, false, 0, elapsed(j));
      // A shared file system may show the file a little after the job ended.
      if (!e.completed && e.result_path.empty()) {
        if (!j.completed_seen) j.completed_seen = Clock::now();
        if (std::chrono::duration<double>(Clock::now() - *j.completed_seen).count() < 30) return std::nullopt;
      }
      return e;
    }
    db::RunEnd e = read_run_result(j.req.run_dir, status == 0 ? 1 : status, false, 0, elapsed(j));
    e.completed = false;
    e.exit_code = status;
    std::string why = "SLURM job " + j.id + " " + s.state + " (exit code " + code + ")";
    if (s.state == "TIMEOUT") {
      const double limit = opt_.time_limit_s > 0 ? opt_.time_limit_s : j.req.time_limit_s;
      char b[96];
      std::snprintf(b, sizeof b, ": exceeded the time limit of %.0f s", limit);
      why += limit > 0 ? b : ": exceeded the partition's time limit";
    } else if (s.state == "FAILED" && !e.message.empty()) {
      why += ": " + e.message;
    }
    e.message = why;
    return e;
  }

  // Neither squeue nor sacct knows the job (purged from slurmctld without
  // accounting): the run's own result decides.
  std::optional<db::RunEnd> vanished(Job& j) {
    if (elapsed(j) < 2 * opt_.poll_seconds + 10) return std::nullopt;  // just submitted or adopted
    const bool have = fs::exists(fs::path(j.req.run_dir) / "result.json");
    db::RunEnd e = read_run_result(j.req.run_dir, have ? 0 : 1, false, 0, elapsed(j));
    if (!e.completed)
      e.message = "SLURM job " + j.id + " is no longer known to squeue or sacct" +
                  (e.message.empty() ? std::string() : ": " + e.message);
    return e;
  }

  SlurmOptions opt_;
  std::string binary_;
  double give_up_s_ = 600;
  std::map<std::int64_t, Job> jobs_;
  std::optional<std::map<std::pair<std::int64_t, int>, std::string>> lookup_;
  std::map<std::int64_t, std::string> adopted_handles_;
  Clock::time_point next_poll_ = Clock::now();
  std::optional<Clock::time_point> failing_since_;
};

}  // namespace

bool slurm_state_final(const std::string& state) {
  static const std::set<std::string> kFinal = {"COMPLETED", "FAILED",    "CANCELLED", "TIMEOUT",
                                               "NODE_FAIL", "OUT_OF_MEMORY", "PREEMPTED", "BOOT_FAIL",
                                               "DEADLINE",  "REVOKED",   "SPECIAL_EXIT"};
  return kFinal.count(state) > 0;
}

std::map<std::string, SlurmJob> slurm_queue() {
  const CmdResult r = run_command({"squeue", "-h", "-t", "all", "-r", "-u", user_name(), "-O",
                                   "JobArrayID:|,State:|,exit_code:|,Name:|,Comment:"},
                                  60);
  if (!r.started) throw ExecutorError("cannot run squeue: " + complaint(r));
  if (r.status != 0) throw ExecutorError("squeue failed: " + complaint(r));
  std::map<std::string, SlurmJob> out;
  std::istringstream lines(r.out);
  std::string line;
  while (std::getline(lines, line)) {
    const auto f = split(line, '|');
    if (f.size() < 5) continue;
    SlurmJob j;
    j.id = trim(f[0]);
    j.state = trim(f[1]);
    // squeue's exit_code is the raw wait status.
    const int raw = std::atoi(trim(f[2]).c_str());
    j.exit_code = (raw >> 8) & 0xff;
    j.signal = raw & 0x7f;
    j.name = trim(f[3]);
    for (std::size_t i = 4; i < f.size(); ++i) j.comment += (i > 4 ? "|" : "") + f[i];
    j.comment = trim(j.comment);
    if (j.id.empty()) continue;
    // Tasks of an array not yet split (pending, or cancelled while pending)
    // come as one line, "12_[0-3,5%2]": one entry per task.
    const auto lb = j.id.find("_[");
    if (lb == std::string::npos) {
      out[j.id] = j;
      continue;
    }
    const std::string base = j.id.substr(0, lb);
    std::string list = j.id.substr(lb + 2);
    list = list.substr(0, list.find_first_of("]%"));
    for (const auto& part : split(list, ',')) {
      const auto dash = part.find('-');
      const long lo = std::atol(part.substr(0, dash).c_str());
      const long hi = dash == std::string::npos ? lo : std::atol(part.substr(dash + 1).c_str());
      for (long t = lo; t <= hi && t - lo < 1000000; ++t) {
        SlurmJob task = j;
        task.id = base + "_" + std::to_string(t);
        out[task.id] = task;
      }
    }
  }
  return out;
}

const SlurmJob* slurm_find(const std::map<std::string, SlurmJob>& queue, const std::string& id) {
  if (const auto it = queue.find(id); it != queue.end()) return &it->second;
  const auto us = id.find('_');
  if (us == std::string::npos) return nullptr;
  const auto it = queue.find(id.substr(0, us));
  return it != queue.end() && slurm_state_final(it->second.state) ? &it->second : nullptr;
}

void slurm_cancel(const std::vector<std::string>& ids) {
  if (ids.empty()) return;
  std::vector<std::string> argv = {"scancel"};
  argv.insert(argv.end(), ids.begin(), ids.end());
  const CmdResult r = run_command(argv, 120);
  if (!r.started) throw ExecutorError("cannot run scancel: " + complaint(r));
  if (r.status != 0) throw ExecutorError("scancel failed: " + complaint(r));
}

std::vector<SlurmRunJob> slurm_jobs_of(const std::map<std::string, SlurmJob>& queue, const std::string& tag) {
  std::vector<SlurmRunJob> out;
  const std::string head = "whipple " + tag + " ";
  for (const auto& [id, j] : queue) {
    if (j.comment.rfind(head, 0) != 0) continue;
    std::vector<std::string> words;
    std::istringstream ws(j.comment.substr(head.size()));
    for (std::string w; ws >> w;) words.push_back(w);
    const auto us = id.find('_');
    std::size_t task = 0;
    if (us != std::string::npos) {
      const std::string t = id.substr(us + 1);
      if (t.empty() || t.find_first_not_of("0123456789") != std::string::npos) continue;  // "12_[3-5]"
      task = std::stoul(t);
    }
    if (task >= words.size()) continue;
    long long run = 0;
    int attempt = 0;
    if (std::sscanf(words[task].c_str(), "r%lld-a%d", &run, &attempt) != 2) continue;
    out.push_back({run, attempt, j});
  }
  return out;
}

void slurm_preflight() {
  for (const char* p : {"sbatch", "squeue", "scancel"})
    if (!on_path(p))
      throw ExecutorError(std::string("`") + p +
                          "` not found on PATH: --executor slurm needs SLURM's client commands "
                          "(sbatch, squeue, scancel; sacct where the cluster keeps accounting)");
  slurm_queue();  // the controller answers
}

std::string slurm_job_tag(const std::string& db_path, const std::string& study_name, std::int64_t study_id) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(db_path), ec);
  if (ec) p = fs::absolute(db_path);
  const std::string key = p.string() + "\n" + study_name + "\n" + std::to_string(study_id);
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : key) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char b[16];
  std::snprintf(b, sizeof b, "%08llx", static_cast<unsigned long long>((h >> 32) ^ (h & 0xffffffffull)));
  return b;
}

double parse_slurm_time(const std::string& text) {
  const std::string s = trim(text);
  auto bad = [&]() -> double {
    throw std::invalid_argument("cannot read the time limit `" + text +
                                "`: expected e.g. `2h`, `30min`, `90 s`, `1d`, `HH:MM:SS` or `D-HH:MM:SS`");
  };
  if (s.empty()) return bad();
  // SLURM's own forms: [D-]HH:MM:SS, MM:SS, a bare number of minutes.
  if (s.find(':') != std::string::npos || s.find_first_not_of("0123456789") == std::string::npos ||
      (s.find('-') != std::string::npos && s.find_first_not_of("0123456789-:") == std::string::npos)) {
    double days = 0;
    std::string rest = s;
    const auto dash = s.find('-');
    if (dash != std::string::npos) {
      if (dash == 0 || s.find_first_not_of("0123456789", 0) < dash) return bad();
      days = std::stod(s.substr(0, dash));
      rest = s.substr(dash + 1);
    }
    const auto parts = split(rest, ':');
    if (parts.size() > 3) return bad();
    for (const auto& p : parts)
      if (p.empty() || p.find_first_not_of("0123456789") != std::string::npos) return bad();
    double v = 0;
    if (dash != std::string::npos) {  // D-HH[:MM[:SS]]
      const double m[3] = {3600, 60, 1};
      for (std::size_t i = 0; i < parts.size(); ++i) v += std::stod(parts[i]) * m[i];
    } else if (parts.size() == 1) {  // minutes
      v = std::stod(parts[0]) * 60;
    } else if (parts.size() == 2) {  // MM:SS
      v = std::stod(parts[0]) * 60 + std::stod(parts[1]);
    } else {  // HH:MM:SS
      v = std::stod(parts[0]) * 3600 + std::stod(parts[1]) * 60 + std::stod(parts[2]);
    }
    v += days * 86400;
    if (!(v > 0)) return bad();
    return v;
  }
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || !std::isfinite(x) || x <= 0) return bad();
  std::string unit = trim(std::string(end));
  static const std::map<std::string, double> kUnits = {
      {"s", 1},     {"sec", 1},     {"min", 60},   {"h", 3600},    {"hr", 3600},
      {"hour", 3600}, {"hours", 3600}, {"d", 86400}, {"day", 86400}, {"days", 86400}};
  const auto u = kUnits.find(unit);
  if (u == kUnits.end()) return bad();
  return x * u->second;
}

std::unique_ptr<Executor> make_slurm_executor(SlurmOptions opt, std::string whipple_binary) {
  return std::make_unique<SlurmExecutor>(std::move(opt), std::move(whipple_binary));
}

}  // namespace whipple::study
