// Checkpoint and restart of `whipple simulate` (docs/checkpoints.md) on a
// small paper shot with every stateful part at work: a 2 mm projectile at
// 2 km/s on a 0.5 mm shield and a 2 mm Type 1 wall at `default`, the wall
// asleep until the debris comes near, generation and merger made frequent
// (stretch 1.5, merge distance 0.7: a few hundred of each), the auto end
// (it ends "perforated"), and the Courant number cut to 0.1 so the run takes
// about 3000 steps. A run killed with SIGKILL at several moments, one of them
// inside a checkpoint write, and resumed each time, must give the result of
// the uninterrupted run bit for bit, timings aside (same thread count).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "solver/checkpoint/archive.h"
#include "solver/checkpoint/run_checkpoint.h"
#include "study/executors/executor.h"
#include "support/cli.h"
#include "support/files.h"

namespace fs = std::filesystem;
using namespace whipple::test_support;

namespace {

const fs::path kScenario =
    fs::path(WHIPPLE_TEST_SOURCE_DIR) / "tests" / "integration" / "data" / "study_tiny_paper.yaml";

std::vector<std::string> shot_options() {
  return {"--set", "velocity=2km/s", "--set", "wall.thickness=2mm", "--set", "resolution=default",
          "--set", "time.end=auto", "--set", "time.courant=0.1", "--set", "sleep_wall=true", "--set",
          "adaptivity={enabled: true, generation_stretch: 1.5, merge_distance: 0.7}",
          "--threads", "1", "-q"};
}

std::vector<std::string> simulate_args(const fs::path& out, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> a{"simulate", kScenario.string(), "--out", out.string()};
  for (const auto& s : shot_options()) a.push_back(s);
  for (const auto& s : extra) a.push_back(s);
  return a;
}

// Removes the value of `"key": {...}` (an object) from a result document.
std::string drop_object(std::string json, const std::string& key) {
  const std::string tag = "\"" + key + "\": {";
  const std::size_t at = json.find(tag);
  if (at == std::string::npos) return json;
  std::size_t i = at + tag.size();
  for (int depth = 1; depth > 0 && i < json.size(); ++i) depth += json[i] == '{' ? 1 : json[i] == '}' ? -1 : 0;
  return json.erase(at, i - at);
}

// result.json without what measures the machine, not the physics: the
// wall time, the performance block and the checkpoint statistics.
std::string without_timings(const std::string& json) {
  std::string s = drop_object(drop_object(json, "performance"), "checkpoints");
  s = std::regex_replace(s, std::regex("\"wall_seconds\": [^,\\n]*"), "");
  return std::regex_replace(s, std::regex("[,\\s]+"), " ");  // the commas the removals leave
}

long json_long(const std::string& json, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(json, m, std::regex("\"" + key + "\": (-?[0-9]+)"))) return -1;
  return std::stol(m[1]);
}

bool has_temporary(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().filename().string().rfind(".checkpoint.bin.tmp", 0) == 0) return true;
  return false;
}

class Checkpoint : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new ScratchDir("whipple_checkpoint");
    const fs::path ref = scratch_->dir / "reference";
    const CliResult r = run_whipple(scratch_->dir, simulate_args(ref));
    ASSERT_EQ(r.status, 0) << r.err;
    reference_ = slurp(ref / "result.json");
    reference_pvd_ = slurp(ref / "particles.pvd");
  }
  static void TearDownTestSuite() {
    delete scratch_;
    scratch_ = nullptr;
  }
  static ScratchDir* scratch_;
  static std::string reference_, reference_pvd_;
};
ScratchDir* Checkpoint::scratch_ = nullptr;
std::string Checkpoint::reference_, Checkpoint::reference_pvd_;

TEST_F(Checkpoint, TheShotExercisesEveryStatefulPart) {
  // What the kill test relies on: the run adapts its particles, sleeps and
  // wakes its wall and ends by the auto rule, over thousands of steps.
  EXPECT_GT(json_long(reference_, "generated"), 100) << reference_;
  EXPECT_GT(json_long(reference_, "merged"), 100);
  EXPECT_GT(json_long(reference_, "steps"), 2000);
  EXPECT_NE(reference_.find("\"end_reason\": \"perforated\""), std::string::npos);
  EXPECT_NE(reference_.find("\"sleep_wall\": true"), std::string::npos);
  EXPECT_EQ(reference_.find("\"checkpoints\""), std::string::npos);  // none asked for
}

TEST_F(Checkpoint, SigkillAtSeveralMomentsThenResumeGivesTheUninterruptedResult) {
  const fs::path run = scratch_->dir / "killed";
  std::mt19937 rng(20261215);
  std::uniform_int_distribution<int> delay_ms(0, 250);
  int kills = 0, kills_in_write = 0, starts = 0;
  int status = -1;
  // A checkpoint every millisecond: writes take most of the run's time, so
  // a kill while the temporary file exists (inside a write) is certain to
  // come within the first few tries.
  for (int attempt = 0; attempt < 40; ++attempt) {
    const std::vector<std::string> args =
        starts == 0 ? simulate_args(run, {"--checkpoint-every", "1ms"})
                    : std::vector<std::string>{"simulate", "--resume", run.string(), "-q", "--threads", "1"};
    const fs::path o = scratch_->dir / ("kill_out" + std::to_string(attempt));
    const fs::path e = scratch_->dir / ("kill_err" + std::to_string(attempt));
    const pid_t pid = spawn_whipple(args, o, e);
    ++starts;
    const bool last_try = kills >= 4 && kills_in_write >= 1;
    if (last_try) {
      status = wait_status(pid);
      EXPECT_EQ(status, 0) << slurp(e);
      break;
    }
    // Wait for a first checkpoint (bounded), then kill: alternately at a
    // random moment and as soon as a write is seen in progress.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    bool exited = false;
    while (!fs::exists(run / "checkpoint.bin") && std::chrono::steady_clock::now() < deadline) {
      if (waitpid(pid, nullptr, WNOHANG) == pid) { exited = true; break; }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ASSERT_FALSE(exited) << "the run ended before its first checkpoint: " << slurp(e);
    if (attempt % 2 == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    } else {
      while (!has_temporary(run) && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
    kill(pid, SIGKILL);
    const int st = wait_status(pid);
    if (st == 0) {  // it finished before the kill landed: start again from scratch
      fs::remove_all(run);
      starts = 0;
      continue;
    }
    ASSERT_EQ(st, -SIGKILL) << slurp(e);
    ++kills;
    if (has_temporary(run)) ++kills_in_write;
    ASSERT_TRUE(fs::exists(run / "checkpoint.bin")) << "a kill lost the last checkpoint";
    ASSERT_FALSE(fs::exists(run / "result.json"));
  }
  ASSERT_EQ(status, 0);
  std::printf("%d kills, %d inside a checkpoint write, %d starts\n", kills, kills_in_write, starts);
  EXPECT_GE(kills, 4);
  EXPECT_GE(kills_in_write, 1) << "no kill landed inside a checkpoint write";
  const std::string result = slurp(run / "result.json");
  EXPECT_EQ(json_long(result, "steps"), json_long(reference_, "steps"));
  EXPECT_EQ(without_timings(result), without_timings(reference_));
  EXPECT_EQ(slurp(run / "particles.pvd"), reference_pvd_);  // the same frames at the same times
  // Finished: the checkpoint and any temporary a kill left are gone.
  EXPECT_FALSE(fs::exists(run / "checkpoint.bin"));
  EXPECT_FALSE(has_temporary(run));
}

TEST_F(Checkpoint, SigtermWritesACheckpointStopsAndResumes) {
  const fs::path run = scratch_->dir / "terminated";
  const fs::path o = scratch_->dir / "term_out", e = scratch_->dir / "term_err";
  // An interval far beyond the run: the only checkpoint is the signal's.
  const pid_t pid = spawn_whipple(simulate_args(run, {"--checkpoint-every", "1h"}), o, e);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(run / "frames" / "frame_00000.vtu") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGTERM);
  const int st = wait_status(pid);
  if (st == 0) GTEST_SKIP() << "the run finished before the signal";
  ASSERT_EQ(st, 3) << slurp(e);
  EXPECT_NE(slurp(e).find("--resume"), std::string::npos) << slurp(e);
  ASSERT_TRUE(fs::exists(run / "checkpoint.bin"));
  EXPECT_FALSE(fs::exists(run / "result.json"));
  const CliResult r = run_whipple(scratch_->dir, {"simulate", "--resume", run.string(), "-q", "--threads", "1"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(without_timings(slurp(run / "result.json")), without_timings(reference_));
}

// A checkpoint made by stopping a run with SIGTERM, for the refusal tests.
fs::path stopped_run(const fs::path& scratch, const std::string& name) {
  const fs::path run = scratch / name;
  const pid_t pid = spawn_whipple(simulate_args(run, {"--checkpoint-every", "1h"}), scratch / (name + "_o"),
                                  scratch / (name + "_e"));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(run / "frames" / "frame_00000.vtu") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  kill(pid, SIGTERM);
  EXPECT_EQ(wait_status(pid), 3) << slurp(scratch / (name + "_e"));
  return run;
}

// Resuming must fail with exit status 2 and `message` on stderr, and leave
// the directory as it was.
void expect_refused(const fs::path& scratch, const std::vector<std::string>& args, const fs::path& run,
                    const std::string& message) {
  const std::string before = slurp(run / "checkpoint.bin");
  const CliResult r = run_whipple(scratch, args);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  EXPECT_EQ(slurp(run / "checkpoint.bin"), before);
  EXPECT_FALSE(fs::exists(run / "result.json"));
}

TEST_F(Checkpoint, DamagedForeignOrMissingCheckpointsAreRefusedWithExitStatus2) {
  const fs::path s = scratch_->dir;
  const fs::path run = stopped_run(s, "refused");
  const std::string good = slurp(run / "checkpoint.bin");
  ASSERT_GT(good.size(), 1000u);
  auto put = [&](const std::string& bytes) {
    std::ofstream(run / "checkpoint.bin", std::ios::binary | std::ios::trunc) << bytes;
  };
  const std::vector<std::string> resume{"simulate", "--resume", run.string(), "-q", "--threads", "1"};

  put(good.substr(0, good.size() / 2));
  expect_refused(s, resume, run, "truncated");

  // One bit inside the particle data (the "simulation" section's payload).
  std::string flipped = good;
  const std::size_t sim_section = good.find("simulation");
  ASSERT_NE(sim_section, std::string::npos);
  flipped[sim_section + 10 + 16 + 200] ^= 0x01;
  put(flipped);
  expect_refused(s, resume, run, "checksum");

  // Another format version: the header's version field, with its section's
  // checksum made right again, so only the version is wrong.
  {
    std::string v = good;
    const std::size_t name = 4, fields = name + 6, payload = fields + 16;  // section "header"
    const std::size_t format_at = payload + 8 + std::strlen("whipple checkpoint");
    std::uint32_t format = 0;
    std::memcpy(&format, v.data() + format_at, 4);
    ASSERT_EQ(format, whipple::solver::checkpoint::kFormatVersion);  // the field is where we think
    format = 99;
    std::memcpy(v.data() + format_at, &format, 4);
    std::uint64_t len = 0;
    std::memcpy(&len, v.data() + fields, 8);
    const std::uint64_t sum = whipple::solver::checkpoint::fnv1a(v.data() + payload, len);
    std::memcpy(v.data() + fields + 8, &sum, 8);
    put(v);
    expect_refused(s, resume, run, "format version 99");
  }

  // Another scenario: the same file with another velocity, given explicitly.
  put(good);
  {
    std::string text = slurp(kScenario);
    text = std::regex_replace(text, std::regex("velocity: 4 km/s"), "velocity: 3 km/s");
    std::ofstream(s / "other.yaml") << text;
    expect_refused(s, {"simulate", (s / "other.yaml").string(), "--resume", run.string(), "-q"}, run,
                   "another scenario");
  }
  // --set with --resume: the checkpoint fixes the options.
  expect_refused(s, {"simulate", "--resume", run.string(), "--set", "velocity=3km/s"}, run,
                 "--set cannot be combined with --resume");

  // Missing.
  fs::remove(run / "checkpoint.bin");
  const CliResult r = run_whipple(s, resume);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no checkpoint"), std::string::npos) << r.err;

  // And the good checkpoint still resumes to the reference result.
  put(good);
  const CliResult ok = run_whipple(s, resume);
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_EQ(without_timings(slurp(run / "result.json")), without_timings(reference_));
}

}  // namespace

namespace {
// What the study orchestrator does with a run directory before it restarts
// a run (study/executors/executor.h): a whole checkpoint is resumed, a damaged one is
// removed with the reason, so the run starts again from t = 0.
TEST_F(Checkpoint, TheStudyResumesAWholeCheckpointAndRerunsADamagedOneFromTheStart) {
  const fs::path run = stopped_run(scratch_->dir, "orchestrated");
  whipple::study::RunRequest r;
  r.run_dir = run.string();
  r.scenario = kScenario.string();
  const std::vector<std::string> shot = shot_options();
  for (std::size_t i = 0; i + 1 < shot.size(); ++i)
    if (shot[i] == "--set") r.overrides.push_back(shot[i + 1]);
  std::string why;
  EXPECT_TRUE(whipple::study::resumable_checkpoint(r, &why)) << why;
  EXPECT_TRUE(why.empty());
  const auto args = whipple::study::simulate_argv("whipple", r, true);
  EXPECT_EQ(std::vector<std::string>(args.begin(), args.begin() + 4),
            (std::vector<std::string>{"whipple", "simulate", "--resume", run.string()}));

  std::string bytes = slurp(run / "checkpoint.bin");
  // A run whose scenario has changed since (here: one more option) would
  // have its checkpoint refused by `simulate`: it is removed before the
  // start, so the run goes on from t = 0 without a refused attempt.
  {
    whipple::study::RunRequest other = r;
    other.overrides.push_back("velocity=3km/s");
    EXPECT_FALSE(whipple::study::resumable_checkpoint(other, &why));
    EXPECT_NE(why.find("another scenario"), std::string::npos) << why;
    EXPECT_FALSE(fs::exists(run / "checkpoint.bin"));
    std::ofstream(run / "checkpoint.bin", std::ios::binary | std::ios::trunc) << bytes;
    EXPECT_TRUE(whipple::study::resumable_checkpoint(r, &why)) << why;
  }
  bytes[bytes.size() / 2] ^= 0x40;
  std::ofstream(run / "checkpoint.bin", std::ios::binary | std::ios::trunc) << bytes;
  EXPECT_FALSE(whipple::study::resumable_checkpoint(r, &why));
  EXPECT_NE(why.find("checkpoint is"), std::string::npos) << why;  // corrupted (or truncated, by its header)
  EXPECT_FALSE(fs::exists(run / "checkpoint.bin"));  // removed: the next start is from t = 0

  EXPECT_FALSE(whipple::study::resumable_checkpoint(r, &why));  // none at all: a fresh start, no reason
  EXPECT_TRUE(why.empty());
}
}  // namespace
