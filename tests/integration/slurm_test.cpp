// `whipple run --executor slurm` against a real SLURM: a one-node cluster
// on this machine (scripts/slurm-cluster: munged, slurmctld and slurmd with
// their own configuration, ports, state and logs in a temporary directory),
// started by each test and always stopped at its end, pass or fail. The
// tests take turns on a lock file, so that ctest -j never runs two clusters.
// The runs are real `whipple simulate` runs of the tiny paper scenario
// (tests/integration/data/study_tiny_paper.yaml, 0.2 s each).
//
// Without the cluster (no root, no slurm-wlm/munge): skipped with the reason,
// unless WHIPPLE_REQUIRE_SLURM=1 (CI, scripts/test), where it fails.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <sqlite3.h>
#include <yaml-cpp/yaml.h>

#include "db/store.h"
#include "study/executors/executor.h"
#include "support/files.h"

namespace fs = std::filesystem;
using whipple::db::OpenMode;
using whipple::db::Store;

namespace {

const std::string kBin = WHIPPLE_BINARY;
const fs::path kSource = WHIPPLE_TEST_SOURCE_DIR;

using whipple::test_support::slurp;
double num(const whipple::db::Cell& c) {
  if (std::holds_alternative<double>(c)) return std::get<double>(c);
  if (std::holds_alternative<std::int64_t>(c)) return double(std::get<std::int64_t>(c));
  return NAN;
}
std::string str(const whipple::db::Cell& c) {
  return std::holds_alternative<std::string>(c) ? std::get<std::string>(c) : "";
}

struct Result {
  int status = -1;
  std::string out;
};
// A shell command, its status and its output (stdout and stderr together).
Result sh(const std::string& cmd) {
  const fs::path o = fs::temp_directory_path() / ("whipple_slurm_sh_" + std::to_string(getpid()));
  const int st = std::system((cmd + " > " + o.string() + " 2>&1").c_str());
  Result r{WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(o)};
  fs::remove(o);
  return r;
}
std::string q(const std::string& s) { return "'" + s + "'"; }

// One cluster at a time on this machine, across test processes.
class TurnLock {
 public:
  TurnLock() {
    fd_ = ::open((fs::temp_directory_path() / "whipple_slurm_test.lock").c_str(), O_RDWR | O_CREAT, 0666);
    if (fd_ >= 0) flock(fd_, LOCK_EX);
  }
  ~TurnLock() {
    if (fd_ >= 0) ::close(fd_);
  }

 private:
  int fd_ = -1;
};

// The cluster of one test: started in the constructor, stopped (daemons by
// their pid files) in the destructor, whatever the test did.
class Cluster {
 public:
  Cluster() {
    dir_ = fs::temp_directory_path() / ("whipple_slurm_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const std::string script = (kSource / "scripts" / "slurm-cluster").string();
    if (geteuid() != 0) {
      why_ = "not root: the test cluster runs slurmctld and slurmd as root (SlurmUser=root)";
      return;
    }
    started_ = true;  // stop whatever part of it started
    const Result r = sh(q(script) + " start " + q((dir_ / "c").string()));
    if (r.status != 0) {
      why_ = "scripts/slurm-cluster start failed (status " + std::to_string(r.status) + "): " + r.out;
      installed_ = r.status != 3;
      return;
    }
    ok_ = true;
    setenv("SLURM_CONF", (dir_ / "c" / "slurm.conf").c_str(), 1);
    setenv("WHIPPLE_SLURM_POLL_SECONDS", "0.3", 1);
  }
  ~Cluster() {
    if (started_) sh(q((kSource / "scripts" / "slurm-cluster").string()) + " stop " + q((dir_ / "c").string()));
    fs::remove_all(dir_);
  }
  bool ok() const { return ok_; }
  // Without root or without the packages a developer may skip; CI may not.
  bool may_skip() const {
    const char* req = std::getenv("WHIPPLE_REQUIRE_SLURM");
    return !(req && std::string(req) == "1") && (geteuid() != 0 || !installed_);
  }
  const std::string& why() const { return why_; }
  const fs::path& dir() const { return dir_; }
  std::string conf() const { return (dir_ / "c" / "slurm.conf").string(); }
  // The daemons' last words, for a failure message.
  std::string logs() const {
    return "\n--- slurmctld.log:\n" + sh("tail -n 15 " + (dir_ / "c" / "log" / "slurmctld.log").string()).out +
           "--- slurmd.log:\n" + sh("tail -n 15 " + (dir_ / "c" / "log" / "slurmd.log").string()).out;
  }
  std::string db(const std::string& name = "s.db") const { return (dir_ / name).string(); }
  fs::path study(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / (name + ".yaml");
    std::ofstream(p) << text;
    return p;
  }

 private:
  fs::path dir_;
  bool ok_ = false, started_ = false, installed_ = true;
  std::string why_;
};

#define START_CLUSTER(c)                                                        \
  TurnLock turn_lock_;                                                          \
  Cluster c;                                                                    \
  if (!c.ok()) {                                                                \
    if (c.may_skip()) GTEST_SKIP() << "no SLURM test cluster: " << c.why();     \
    FAIL() << "no SLURM test cluster (WHIPPLE_REQUIRE_SLURM=1): " << c.why();  \
  }

const std::string kScenario = (kSource / "tests" / "integration" / "data" / "study_tiny_paper.yaml").string();

// A search of 5 runs (both ends, then three midpoints) and a sweep of 2.
std::string tiny_study(const std::string& name, const std::string& extra_series = "") {
  return "study:\n"
         "  name: " + name + "\n"
         "  scenario: " + kScenario + "\n"
         "  resolution: coarse\n"
         "  max_attempts: 3\n"
         "  set: {time.end: 3 us}\n"
         "  series:\n"
         "    - name: limit\n"
         "      wall_type: 1\n"
         "      wall_thickness: 1 mm\n"
         "      projectile_mass: 0.11 g/cm\n"
         "      shield_thickness: 0.5 mm\n"
         "      search: {variable: velocity, bracket: [0.5 km/s, 3 km/s], tolerance: 0.4 km/s}\n"
         "    - name: threat\n"
         "      wall_type: none\n"
         "      projectile_mass: 0.11 g/cm\n"
         "      shield_thickness: 0.5 mm\n"
         "      sweep: {variable: velocity, values: [2 km/s, 3 km/s]}\n" + extra_series;
}

Result cli(const std::string& args) { return sh(q(kBin) + " " + args); }

pid_t spawn_whipple(const std::string& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", ("exec " + q(kBin) + " " + args + " > " + q(log.string()) + " 2>&1").c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}
int wait_status(pid_t pid) {
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
}

// Every job the controller has had (MinJobAge keeps them; one line per array
// task): id → comment.
std::map<std::string, std::string> jobs_in_squeue() {
  const Result r = sh("squeue -h -t all -r -O 'JobArrayID:|,Comment:'");
  std::map<std::string, std::string> out;
  std::istringstream lines(r.out);
  for (std::string l; std::getline(lines, l);) {
    const auto bar = l.find('|');
    if (bar == std::string::npos) continue;
    std::string c = l.substr(bar + 1);
    while (!c.empty() && c.back() == ' ') c.pop_back();
    const std::string id = l.substr(0, bar);
    // An array not split into tasks: "3_[0-3]" (the tests' arrays are one range).
    int lo = 0, hi = -1;
    if (const auto at = id.find("_["); at != std::string::npos &&
                                       std::sscanf(id.c_str() + at, "_[%d-%d]", &lo, &hi) == 2) {
      for (int t = lo; t <= hi; ++t) out[id.substr(0, at) + "_" + std::to_string(t)] = c;
    } else {
      out[id] = c;
    }
  }
  return out;
}
// Jobs in SLURM's job completion record (sacct --completion, no slurmdbd):
// id → state.
std::map<std::string, std::string> jobs_in_sacct() {
  const Result r = sh("sacct --completion -n -P -o JobID,State");
  std::map<std::string, std::string> out;
  std::istringstream lines(r.out);
  for (std::string l; std::getline(lines, l);) {
    const auto bar = l.find('|');
    if (bar != std::string::npos) out[l.substr(0, bar)] = l.substr(bar + 1);
  }
  return out;
}
// Jobs whose comment names this run (`whipple TAG r<id>-a<n>` per task).
int jobs_of_run(const std::map<std::string, std::string>& jobs, std::int64_t run) {
  int n = 0;
  for (const auto& [id, comment] : jobs) {
    std::istringstream ws(comment);
    std::vector<std::string> w;
    for (std::string x; ws >> x;) w.push_back(x);
    const auto us = id.find('_');
    const std::size_t task = us == std::string::npos ? 0 : std::stoul(id.substr(us + 1));
    if (w.size() > task + 2 && w[0] == "whipple" && w[2 + task].rfind("r" + std::to_string(run) + "-a", 0) == 0) ++n;
  }
  return n;
}

// (series key, value) → outcome, Ê_max, state; and series key → state, threshold, Ê_max,b.
struct StudyResult {
  std::map<std::pair<std::string, double>, std::tuple<std::string, double, std::string>> runs;
  std::map<std::string, std::tuple<std::string, double, double>> series;
};
StudyResult results(const std::string& db) {
  Store s = Store::open(db, OpenMode::ReadOnly);
  StudyResult r;
  // NULL (no threshold for a sweep) as a number that compares equal to itself.
  auto v = [](const whipple::db::Cell& c) { return std::isnan(num(c)) ? -1e300 : num(c); };
  for (const auto& row : s.query("SELECT se.key, r.value, r.outcome, r.e_max, r.state FROM runs r "
                                 "JOIN series se ON se.id = r.series_id").rows)
    r.runs[{str(row[0]), num(row[1])}] = {str(row[2]), v(row[3]), str(row[4])};
  for (const auto& row : s.query("SELECT key, state, threshold, e_max_b FROM series").rows)
    r.series[str(row[0])] = {str(row[1]), v(row[2]), v(row[3])};
  return r;
}

bool wait_for(const std::function<bool()>& f, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return f();
}
int count_rows(const std::string& db, const std::string& sql) {
  Store s = Store::open(db, OpenMode::ReadOnly);
  return static_cast<int>(num(s.query(sql).rows.at(0).at(0)));
}

}  // namespace

TEST(Slurm, StudyThroughSlurmEqualsTheLocalExecutorsAndEachRunIsOneJob) {
  START_CLUSTER(c);
  const fs::path study = c.study("tiny", tiny_study("tiny-slurm"));
  const Result local = cli("run " + q(study.string()) + " --db " + q(c.db("local.db")) + " --jobs 2 --quiet");
  ASSERT_EQ(local.status, 0) << local.out;
  const Result slurm = cli("run " + q(study.string()) + " --db " + q(c.db()) +
                               " --executor slurm --max-concurrent 4 --time-limit 10min --quiet");
  ASSERT_EQ(slurm.status, 0) << slurm.out << c.logs();
  const StudyResult a = results(c.db("local.db")), b = results(c.db());
  // The same runs, outcomes and Ê_max (the same program on the same input,
  // one thread: bit for bit), the same thresholds and Ê_max,b.
  ASSERT_EQ(a.runs.size(), 7u);
  EXPECT_EQ(a.runs, b.runs);
  EXPECT_EQ(a.series, b.series);
  EXPECT_EQ(std::get<0>(b.series.begin()->second), "converged");
  // Each run is one job: 7 in sacct (the completion file) and 7 in squeue,
  // all COMPLETED; the first pass's four runs went as one array.
  const auto acct = jobs_in_sacct(), queue = jobs_in_squeue();
  EXPECT_EQ(acct.size(), 7u);
  for (const auto& [id, state] : acct) EXPECT_EQ(state, "COMPLETED") << id;
  EXPECT_EQ(queue.size(), 7u);
  EXPECT_TRUE(queue.count("1_3")) << "the first four runs are one job array";
  Store s = Store::open(c.db(), OpenMode::ReadOnly);
  for (const auto& row : s.query("SELECT id, executor_handle FROM runs").rows) {
    EXPECT_EQ(jobs_of_run(queue, std::get<std::int64_t>(row[0])), 1) << "run " << num(row[0]);
    EXPECT_EQ(str(row[1]).rfind("slurm:", 0), 0u) << str(row[1]);
    EXPECT_TRUE(queue.count(str(row[1]).substr(6))) << str(row[1]);
  }
  // Each job had the time limit asked for (10 min).
  const Result limit = sh("scontrol show job -o 1_0");
  EXPECT_NE(limit.out.find("TimeLimit=00:10:00"), std::string::npos) << limit.out;
  // status lists the jobs as done, with their ids.
  const Result st = cli("status --db " + q(c.db()));
  EXPECT_EQ(st.status, 0);
  EXPECT_NE(st.out.find("SLURM jobs: queued 0 running 0 done 7 failed 0"), std::string::npos) << st.out;
  EXPECT_NE(st.out.find("1_0 (run 1)"), std::string::npos) << st.out;
}

TEST(Slurm, AJobCancelledWithScancelMidRunIsRetriedAndTheStudyCompletes) {
  START_CLUSTER(c);
  // One run of about 2.5 s (a Courant number of 0.01), long enough to be
  // cancelled while it runs.
  const fs::path study = c.study("slow", "study:\n"
                                         "  name: slow\n"
                                         "  scenario: " + kScenario + "\n"
                                         "  resolution: coarse\n"
                                         "  max_attempts: 3\n"
                                         "  set: {time.end: 3 us, time.courant: 0.01}\n"
                                         "  series:\n"
                                         "    - name: threat\n"
                                         "      wall_type: none\n"
                                         "      projectile_mass: 0.11 g/cm\n"
                                         "      shield_thickness: 0.5 mm\n"
                                         "      sweep: {variable: velocity, values: [2 km/s]}\n");
  const fs::path log = c.dir() / "run.log";
  const pid_t pid = spawn_whipple("run " + q(study.string()) + " --db " + q(c.db()) + " --executor slurm", log);
  std::string job;
  const bool running = wait_for([&] {
    const Result r = sh("squeue -h -t running -o %i");
    job = r.out.substr(0, r.out.find('\n'));
    return !job.empty();
  }, 30);
  ASSERT_TRUE(running) << slurp(log) << c.logs();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // mid-run
  ASSERT_EQ(sh("scancel " + job).status, 0);
  const int status = wait_status(pid);
  const std::string out = slurp(log);
  EXPECT_EQ(status, 0) << out << c.logs();
  // The first attempt ended CANCELLED (SLURM's state and exit code in the
  // message), the second completed.
  EXPECT_NE(out.find("FAILED (attempt 1 of 3, will retry): SLURM job " + job + " CANCELLED (exit code"),
            std::string::npos) << out;
  Store s = Store::open(c.db(), OpenMode::ReadOnly);
  const auto r = s.query("SELECT state, attempts, e_max, executor_handle, id FROM runs");
  ASSERT_EQ(r.rows.size(), 1u);
  EXPECT_EQ(str(r.rows[0][0]), "completed");
  EXPECT_EQ(num(r.rows[0][1]), 1.0);  // one failed attempt
  EXPECT_GT(num(r.rows[0][2]), 0.0);
  EXPECT_NE(str(r.rows[0][3]), "slurm:" + job);  // the second job's id
  // Two jobs for the run: the cancelled one and its retry.
  const auto acct = jobs_in_sacct();
  ASSERT_EQ(acct.size(), 2u);
  EXPECT_EQ(acct.at(job).rfind("CANCELLED", 0), 0u) << acct.at(job);
  EXPECT_EQ(jobs_of_run(jobs_in_squeue(), std::get<std::int64_t>(r.rows[0][4])), 2);
}

TEST(Slurm, OrchestratorKilledWhileJobsQueuedAdoptsThemOnResumeAndSubmitsNothingTwice) {
  START_CLUSTER(c);
  const fs::path study = c.study("tiny", tiny_study("tiny-kill"));
  const fs::path log1 = c.dir() / "run1.log", log2 = c.dir() / "run2.log";
  // The first pass's four jobs wait 4 s before they may start (--begin).
  const pid_t pid = spawn_whipple("run " + q(study.string()) + " --db " + q(c.db()) +
                                      " --executor slurm --sbatch-arg=--begin=now+4",
                                  log1);
  const bool queued = wait_for([&] {
    return fs::exists(c.db()) &&
           count_rows(c.db(), "SELECT count(*) FROM runs WHERE state = 'running' AND executor_handle LIKE 'slurm:%'") == 4;
  }, 30);
  ASSERT_TRUE(queued) << slurp(log1) << c.logs();
  const Result pending = sh("squeue -h -t pending -r -o %i");
  kill(pid, SIGKILL);
  EXPECT_EQ(wait_status(pid), -SIGKILL);
  EXPECT_EQ(std::count(pending.out.begin(), pending.out.end(), '\n'), 4) << pending.out;
  // One run as if the orchestrator had died between sbatch and storing the
  // job id: its job is found by the run id its comment carries.
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(c.db().c_str(), &db), SQLITE_OK);
    const int rc = sqlite3_exec(db, "UPDATE runs SET executor_handle = '' WHERE id = 2", nullptr, nullptr, nullptr);
    sqlite3_close(db);
    ASSERT_EQ(rc, SQLITE_OK);
  }
  const Result resumed = cli("run " + q(study.string()) + " --db " + q(c.db()) + " --executor slurm");
  ASSERT_EQ(resumed.status, 0) << resumed.out << c.logs();
  EXPECT_NE(resumed.out.find("0 run(s) left running by a stopped orchestrator will run again, 4 adopted"),
            std::string::npos) << resumed.out;
  // The uninterrupted study's runs, and one job per run: none submitted twice.
  Store s = Store::open(c.db(), OpenMode::ReadOnly);
  const auto runs = s.query("SELECT id, state, attempts, executor_handle FROM runs ORDER BY id");
  ASSERT_EQ(runs.rows.size(), 7u);
  const auto acct = jobs_in_sacct(), queue = jobs_in_squeue();
  EXPECT_EQ(acct.size(), 7u);
  EXPECT_EQ(queue.size(), 7u);
  for (const auto& row : runs.rows) {
    EXPECT_EQ(str(row[1]), "completed") << "run " << num(row[0]);
    EXPECT_EQ(num(row[2]), 0.0);
    EXPECT_EQ(jobs_of_run(queue, std::get<std::int64_t>(row[0])), 1) << "run " << num(row[0]);
  }
  EXPECT_EQ(str(runs.rows[1][3]), "slurm:1_1");  // found by its comment, stored at its end
}

TEST(Slurm, RefusedSubmissionMissingSbatchAndUnreachableControllerAreClearErrorsThatLoseNothing) {
  START_CLUSTER(c);
  const fs::path study = c.study("tiny", tiny_study("tiny-errors"));
  const std::string run = "run " + q(study.string()) + " --db " + q(c.db()) + " --executor slurm";
  // sbatch refuses (no such partition): exit 1, the runs back in the queue, no job.
  const Result refused = cli(run + " --partition no-such-partition");
  EXPECT_EQ(refused.status, 1);
  EXPECT_NE(refused.out.find("sbatch refused the submission"), std::string::npos) << refused.out;
  EXPECT_NE(refused.out.find("no-such-partition"), std::string::npos) << refused.out;
  EXPECT_EQ(count_rows(c.db(), "SELECT count(*) FROM runs WHERE state != 'pending' OR executor_handle != ''"), 0);
  EXPECT_EQ(count_rows(c.db(), "SELECT count(*) FROM runs"), 4);
  EXPECT_TRUE(jobs_in_squeue().empty());
  const std::string before = slurp(c.db());
  // No sbatch on PATH, and a controller that does not answer (a port nobody
  // listens on): refused before anything is written.
  const Result missing = sh("PATH=/nonexistent " + q(kBin) + " " + run);
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.out.find("`sbatch` not found on PATH"), std::string::npos) << missing.out;
  const fs::path bad_conf = c.dir() / "unreachable.conf";
  {
    std::string conf = slurp(c.conf());
    const auto at = conf.find("SlurmctldPort=");
    conf.replace(at, conf.find('\n', at) - at, "SlurmctldPort=9");
    const auto mt = conf.find("MessageTimeout=");
    conf.replace(mt, conf.find('\n', mt) - mt, "MessageTimeout=2");  // give up sooner
    std::ofstream(bad_conf) << conf;
  }
  const Result unreachable = sh("SLURM_CONF=" + q(bad_conf.string()) + " " + q(kBin) + " " + run);
  EXPECT_EQ(unreachable.status, 1);
  EXPECT_NE(unreachable.out.find("Unable to contact slurm controller"), std::string::npos) << unreachable.out;
  EXPECT_EQ(slurp(c.db()), before);
  const Result fresh = sh("SLURM_CONF=" + q(bad_conf.string()) + " " + q(kBin) + " run " + q(study.string()) +
                          " --db " + q(c.db("fresh.db")) + " --executor slurm");
  EXPECT_EQ(fresh.status, 1);
  EXPECT_FALSE(fs::exists(c.db("fresh.db")));
  // Bad options: exit 2, nothing written.
  for (const std::string& bad : {std::string(" --time-limit 2fortnights"), std::string(" --max-concurrent 0"),
                                 std::string(" --sbatch-arg=--job-name=x"), std::string(" --jobs 4")}) {
    const Result r = cli(run + bad);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.out;
  }
  EXPECT_EQ(cli("run " + q(study.string()) + " --db " + q(c.db()) + " --partition p").status, 2);
  EXPECT_EQ(slurp(c.db()), before);
  // Nothing was lost: the same command, fixed, runs the study to its end.
  const Result ok = cli(run + " --quiet");
  EXPECT_EQ(ok.status, 0) << ok.out << c.logs();
  EXPECT_EQ(count_rows(c.db(), "SELECT count(*) FROM runs WHERE state = 'completed'"), 7);
  EXPECT_EQ(jobs_in_sacct().size(), 7u);
}

TEST(Slurm, StatusShowsQueuedJobsAndCancelStopsTheStudyAndItsJobs) {
  START_CLUSTER(c);
  const fs::path study = c.study("tiny", tiny_study("tiny-cancel"));
  const fs::path log = c.dir() / "run.log";
  const pid_t pid = spawn_whipple("run " + q(study.string()) + " --db " + q(c.db()) +
                                      " --executor slurm --sbatch-arg=--begin=now+60",
                                  log);
  ASSERT_TRUE(wait_for([&] {
    return fs::exists(c.db()) &&
           count_rows(c.db(), "SELECT count(*) FROM runs WHERE executor_handle LIKE 'slurm:%'") == 4;
  }, 30)) << slurp(log) << c.logs();
  const Result st = cli("status --db " + q(c.db()));
  EXPECT_EQ(st.status, 0);
  EXPECT_NE(st.out.find("SLURM jobs: queued 4 running 0 done 0 failed 0"), std::string::npos) << st.out;
  EXPECT_NE(st.out.find("queued: 1_0 (run 1) 1_1 (run 2) 1_2 (run 3) 1_3 (run 4)"), std::string::npos) << st.out;
  // cancel stops the orchestrator (which leaves its jobs), then the jobs.
  const Result cancel = cli("cancel --db " + q(c.db()) + " --study tiny-cancel");
  EXPECT_EQ(cancel.status, 0) << cancel.out;
  EXPECT_NE(cancel.out.find("cancelled 4 SLURM job(s): 1_0 1_1 1_2 1_3"), std::string::npos) << cancel.out;
  EXPECT_EQ(wait_status(pid), 130) << slurp(log);
  // Nothing left queued or running; the array, cancelled before it was
  // split into tasks, is one CANCELLED record.
  EXPECT_EQ(sh("squeue -h -t pending,running -o %i").out, "");
  const auto acct = jobs_in_sacct();
  ASSERT_EQ(acct.size(), 1u);
  EXPECT_EQ(acct.begin()->second.rfind("CANCELLED", 0), 0u) << acct.begin()->second;
  // The runs are back in the queue with no attempt spent; the study resumes.
  EXPECT_EQ(count_rows(c.db(), "SELECT count(*) FROM runs WHERE state = 'pending' AND attempts = 0"), 4);
  const Result again = cli("cancel --db " + q(c.db()));
  EXPECT_EQ(again.status, 0);
  EXPECT_NE(again.out.find("no SLURM jobs queued or running"), std::string::npos) << again.out;
  const Result resumed = cli("run " + q(study.string()) + " --db " + q(c.db()) + " --executor slurm --quiet");
  EXPECT_EQ(resumed.status, 0) << resumed.out << c.logs();
  EXPECT_EQ(count_rows(c.db(), "SELECT count(*) FROM runs WHERE state = 'completed' AND attempts = 0"), 7);
  // The cancelled array and one job for each of the 7 runs.
  const auto after = jobs_in_sacct();
  EXPECT_EQ(after.size(), 8u);
  EXPECT_EQ(std::count_if(after.begin(), after.end(), [](const auto& j) { return j.second == "COMPLETED"; }), 7);
}

// Without a cluster: what `--time-limit` reads, and how a job's comment
// names its runs (one word per array task).
TEST(Slurm, TimeLimitsAndJobCommentsAreReadWithoutACluster) {
  using whipple::study::parse_slurm_time;
  EXPECT_DOUBLE_EQ(parse_slurm_time("2h"), 7200);
  EXPECT_DOUBLE_EQ(parse_slurm_time("1.5 h"), 5400);
  EXPECT_DOUBLE_EQ(parse_slurm_time("30min"), 1800);
  EXPECT_DOUBLE_EQ(parse_slurm_time("90 s"), 90);
  EXPECT_DOUBLE_EQ(parse_slurm_time("1d"), 86400);
  EXPECT_DOUBLE_EQ(parse_slurm_time("45"), 45 * 60);             // sbatch: a bare number is minutes
  EXPECT_DOUBLE_EQ(parse_slurm_time("10:30"), 10 * 60 + 30);     // MM:SS
  EXPECT_DOUBLE_EQ(parse_slurm_time("01:30:00"), 5400);          // HH:MM:SS
  EXPECT_DOUBLE_EQ(parse_slurm_time("1-12"), 36 * 3600);         // D-HH
  EXPECT_DOUBLE_EQ(parse_slurm_time("2-00:30:00"), 2 * 86400 + 1800);
  for (const char* bad : {"", "2x", "-5 min", "0 s", "1:2:3:4", "h", "2 fortnights", "1-"})
    EXPECT_THROW(parse_slurm_time(bad), std::invalid_argument) << bad;

  std::map<std::string, whipple::study::SlurmJob> q;
  auto add = [&](const std::string& id, const std::string& state, const std::string& comment) {
    whipple::study::SlurmJob j;
    j.id = id;
    j.state = state;
    j.comment = comment;
    q[id] = j;
  };
  add("7_0", "RUNNING", "whipple abcd1234 r3-a0 r4-a1");
  add("7_1", "PENDING", "whipple abcd1234 r3-a0 r4-a1");
  add("8", "PENDING", "whipple abcd1234 r5-a2");
  add("9", "PENDING", "whipple ffff0000 r5-a2");  // another study
  add("10", "CANCELLED", "whipple abcd1234 r6-a0 r7-a0");  // an array cancelled task by task
  const auto jobs = whipple::study::slurm_jobs_of(q, "abcd1234");
  std::map<std::int64_t, std::pair<int, std::string>> by_run;
  for (const auto& j : jobs) by_run[j.run_id] = {j.attempt, j.job.id};
  ASSERT_EQ(by_run.size(), 4u);
  EXPECT_EQ(by_run[3], std::make_pair(0, std::string("7_0")));
  EXPECT_EQ(by_run[4], std::make_pair(1, std::string("7_1")));
  EXPECT_EQ(by_run[5], std::make_pair(2, std::string("8")));
  EXPECT_EQ(by_run[6], std::make_pair(0, std::string("10")));
  // A task of that cancelled array is found under the array's id; a task of
  // a running array never is.
  ASSERT_NE(whipple::study::slurm_find(q, "10_1"), nullptr);
  EXPECT_EQ(whipple::study::slurm_find(q, "10_1")->state, "CANCELLED");
  EXPECT_EQ(whipple::study::slurm_find(q, "8_3"), nullptr);
}

TEST(Slurm, ARunNearItsTimeLimitCheckpointsRequeuesItselfAndContinues) {
  START_CLUSTER(c);
  // One run of over a minute (default resolution, a Courant number of
  // 0.0008) under a time limit of one minute: SLURM's warning
  // (--signal=B:USR1@15) comes before the limit, the run writes a
  // checkpoint and stops, its job requeues itself and continues from the
  // checkpoint, the same job id, until the run completes. SLURM holds a
  // requeued job back for a couple of minutes (BeginTime); the test lets it
  // start after 5 s.
  const fs::path study = c.study("requeue", "study:\n"
                                            "  name: requeue\n"
                                            "  scenario: " + kScenario + "\n"
                                            "  resolution: default\n"
                                            "  max_attempts: 1\n"
                                            "  run_time_limit: 1 min\n"
                                            "  run_checkpoint_every: 5 s\n"
                                            "  set: {time.end: 3 us, time.courant: 0.0008}\n"
                                            "  series:\n"
                                            "    - name: threat\n"
                                            "      wall_type: none\n"
                                            "      projectile_mass: 0.11 g/cm\n"
                                            "      shield_thickness: 0.5 mm\n"
                                            "      sweep: {variable: velocity, values: [3 km/s]}\n");
  const fs::path log = c.dir() / "run.log";
  const pid_t pid = spawn_whipple("run " + q(study.string()) + " --db " + q(c.db()) + " --executor slurm", log);
  // Not at once: a job started within a second or so of its requeue can
  // meet its previous credential still being revoked ("Killing non-startable
  // batch job: Job credential revoked", exit status 1), which SLURM's own
  // hold-back avoids; 5 s of it are enough.
  int releases = 0;
  std::map<std::string, std::chrono::steady_clock::time_point> held_since;
  const bool ended = wait_for([&] {
    const Result held = sh("squeue -h -t pending -o '%i %r'");
    std::istringstream lines(held.out);
    const auto now = std::chrono::steady_clock::now();
    std::set<std::string> seen;
    for (std::string id, reason; lines >> id >> reason;) {
      if (reason != "BeginTime") continue;
      seen.insert(id);
      const auto since = held_since.emplace(id, now).first->second;
      if (now - since < std::chrono::seconds(5)) continue;
      if (sh("scontrol update jobid=" + id + " starttime=now").status == 0) ++releases;
      held_since.erase(id);
    }
    for (auto it = held_since.begin(); it != held_since.end();)
      it = seen.count(it->first) ? std::next(it) : held_since.erase(it);
    return waitpid(pid, nullptr, WNOHANG) == pid;
  }, 600);
  ASSERT_TRUE(ended) << slurp(log) << c.logs();
  Store s = Store::open(c.db(), OpenMode::ReadOnly);
  const auto r = s.query("SELECT state, attempts, run_dir, executor_handle, message FROM runs");
  ASSERT_EQ(r.rows.size(), 1u);
  const fs::path run_dir = str(r.rows[0][2]);
  const std::string sim_log = slurp(run_dir / "simulate.log");
  std::string job_out;
  for (const auto& e : fs::directory_iterator(run_dir))
    if (e.path().filename().string().rfind("slurm-", 0) == 0) job_out += slurp(e.path());
  ASSERT_EQ(str(r.rows[0][0]), "completed") << str(r.rows[0][4]) << slurp(log) << "\n--- simulate.log:\n"
                                            << sim_log << "\n--- job output:\n" << job_out << c.logs();
  EXPECT_EQ(num(r.rows[0][1]), 0.0);  // no failed attempt: the requeues are one attempt
  EXPECT_NE(sim_log.find("requeued after a checkpoint at the time-limit warning"), std::string::npos) << sim_log;
  EXPECT_GE(releases, 1);
  const YAML::Node result = YAML::LoadFile((run_dir / "result.json").string());
  EXPECT_GT(result["checkpoints"]["resumed_from_time_s"].as<double>(), 0.0);
  EXPECT_EQ(result["status"].as<std::string>(), "completed");
  EXPECT_FALSE(fs::exists(run_dir / "checkpoint.bin"));
  // One job id throughout, restarted by SLURM.
  const std::string job = str(r.rows[0][3]).substr(6);
  EXPECT_NE(sh("scontrol show job " + job).out.find("Restarts="), std::string::npos);
  EXPECT_EQ(sh("scontrol show job " + job).out.find("Restarts=0"), std::string::npos);
}
