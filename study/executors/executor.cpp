#include "study/executors/executor.h"

#include "solver/checkpoint/run_checkpoint.h"
#include "study/input/scenario_io.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "study/input/units.h"

namespace whipple::study {

namespace fs = std::filesystem;

std::string this_host() {
  char b[256] = {0};
  if (gethostname(b, sizeof b - 1) != 0) return "unknown";
  return b;
}

namespace {
std::string tail_of_file(const std::string& path, std::size_t max_chars) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::ostringstream s;
  s << in.rdbuf();
  std::string t = s.str();
  if (t.size() > max_chars) t = "…" + t.substr(t.size() - max_chars);
  while (!t.empty() && (t.back() == '\n' || t.back() == ' ')) t.pop_back();
  return t;
}
std::optional<double> opt_number(const YAML::Node& n) {
  if (!n || !n.IsScalar()) return std::nullopt;
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) return std::nullopt;
    return v;
  } catch (...) {
    return std::nullopt;
  }
}
}  // namespace

db::RunEnd read_run_result(const std::string& run_dir, int exit_code, bool timed_out,
                           double time_limit_s, double wall_seconds) {
  db::RunEnd e;
  e.ended_at = db::utc_now_iso8601();
  e.exit_code = exit_code;
  e.wall_seconds = wall_seconds;
  const std::string path = (fs::path(run_dir) / "result.json").string();
  YAML::Node r;
  bool have = false;
  if (fs::exists(path)) {
    try {
      r = YAML::LoadFile(path);
      have = r.IsMap();
    } catch (const std::exception& ex) {
      e.message = std::string("result.json is not valid JSON: ") + ex.what();
    }
  }
  if (have) {
    e.result_path = path;
    if (r["whipple_version"]) e.code_version = r["whipple_version"].as<std::string>("");
    if (auto w = opt_number(r["wall_seconds"])) e.wall_seconds = w;
    if (r["message"]) e.message = r["message"].as<std::string>("");
    if (r["end_reason"] && r["end_reason"].IsScalar()) e.end_reason = r["end_reason"].as<std::string>("");
    const YAML::Node in = r["input"];
    if (in && in.IsMap() && in["fingerprint"] && in["fingerprint"].IsScalar())
      e.fingerprint = in["fingerprint"].as<std::string>("");
  }
  if (timed_out) {
    e.completed = false;
    char b[96];
    std::snprintf(b, sizeof b, "exceeded the time limit of %.0f s", time_limit_s);
    e.message = b;
    return e;
  }
  if (exit_code < 0) {
    e.completed = false;
    e.message = "killed by signal " + std::to_string(-exit_code) + " (" + strsignal(-exit_code) + ")";
    return e;
  }
  if (exit_code == 3) {  // simulate's kExitCheckpointed
    e.completed = false;
    e.message = "stopped by a signal after writing a checkpoint (the next attempt continues from it)";
    return e;
  }
  if (exit_code != 0) {
    e.completed = false;
    if (e.message.empty()) {
      const std::string log = tail_of_file((fs::path(run_dir) / "simulate.log").string(), 400);
      e.message = (exit_code == 2 ? "bad input (exit status 2)" : "exit status " + std::to_string(exit_code)) +
                  (log.empty() ? std::string() : ": " + log);
    }
    return e;
  }
  if (!have) {
    e.completed = false;
    if (e.message.empty()) e.message = "exit status 0 but no result.json";
    return e;
  }
  const std::string status = r["status"] ? r["status"].as<std::string>("") : "";
  if (status != "completed") {
    e.completed = false;
    if (e.message.empty()) e.message = "result.json status is `" + status + "`";
    return e;
  }
  e.completed = true;
  if (r["outcome"]) e.outcome = r["outcome"].as<std::string>("");
  if (!e.outcome.empty() && e.outcome != "P" && e.outcome != "SP" && e.outcome != "NP") {
    e.completed = false;
    e.message = "result.json has an unknown outcome `" + e.outcome + "`";
    return e;
  }
  e.e_max = opt_number(r["e_max_J_per_m2"]);
  e.e_max_x = opt_number(r["e_max_x_m"]);
  // Absent in older results: left absent, never taken as 0.
  e.i_max = opt_number(r["i_max_N_s_per_m2"]);
  e.i_max_x = opt_number(r["i_max_x_m"]);
  return e;
}

// --- the command line of a run, and its checkpoint ---------------------------------

std::vector<std::string> simulate_argv(const std::string& binary, const RunRequest& r, bool resume) {
  std::vector<std::string> a = {binary, "simulate"};
  if (resume) {
    // The checkpoint names the scenario, its options and the interval.
    a.insert(a.end(), {"--resume", r.run_dir});
  } else {
    a.insert(a.end(), {r.scenario, "--out", r.run_dir});
  }
  a.insert(a.end(), {"--quiet", "--threads", std::to_string(r.threads)});
  if (!resume && r.checkpoint_every_s > 0) {
    char b[48];
    std::snprintf(b, sizeof b, "%.17gs", r.checkpoint_every_s);
    a.insert(a.end(), {"--checkpoint-every", b});
  }
  if (!resume)
    for (const auto& o : r.overrides) a.insert(a.end(), {"--set", o});
  return a;
}

bool resumable_checkpoint(const RunRequest& r, std::string* why) {
  namespace ck = solver::checkpoint;
  if (why) why->clear();
  const fs::path file = fs::path(r.run_dir) / ck::kFileName;
  std::error_code ec;
  if (!fs::exists(file, ec)) return false;
  std::string stored;
  try {
    (void)ck::Archive::for_loading(ck::read_file(file));  // every section whole, every checksum right
    stored = ck::read_header(file).fingerprint;           // and of this format version
  } catch (const ck::CheckpointError& e) {
    if (why) *why = e.what();
    fs::remove(file, ec);
    return false;
  }
  // And of this run's scenario as it is now: a checkpoint that `simulate`
  // would refuse (a material the run uses was edited since) is removed here,
  // so the run starts again from t = 0 within the same attempt instead of
  // spending one on the refusal.
  std::string changed;
  try {
    if (!fingerprint_matches(stored, load_scenario(r.scenario, r.overrides)))
      changed = "it was written for another scenario (the scenario file, a material the run uses or its "
                "options have changed since)";
  } catch (const std::exception& e) {
    changed = std::string("its scenario does not load: ") + e.what();
  }
  if (changed.empty()) return true;
  if (why) *why = changed;
  fs::remove(file, ec);
  return false;
}

// --- the synthetic law of the testing executor --------------------------------

double FakeLaw::e_max_b(const std::string& wall_type, double hr) {
  // The paper's order (Figure 7): hybrids beat Type 1, B beats A.
  static const std::map<std::string, double> f = {
      {"1", 1.0}, {"2-A", 1.2}, {"2-B", 1.4}, {"3-A", 1.3}, {"3-B", 1.6}};
  const auto it = f.find(wall_type);
  return 0.71e6 * (it == f.end() ? 1.0 : it->second) * hr / 16e-3;
}

double FakeLaw::refinement(const std::string& resolution, double gain) {
  const int level = resolution == "fine" ? 2 : resolution == "default" ? 1 : 0;
  return std::pow(1 + gain, level);
}

namespace {

class FakeExecutor final : public Executor {
 public:
  explicit FakeExecutor(int jobs) : jobs_(jobs) {
    if (const char* s = std::getenv("WHIPPLE_FAKE_SECONDS")) seconds_ = std::atof(s);
    if (const char* s = std::getenv("WHIPPLE_FAKE_FAIL_ATTEMPTS")) fail_attempts_ = std::atoi(s);
    if (const char* s = std::getenv("WHIPPLE_FAKE_REFINE_GAIN")) refine_gain_ = std::atof(s);
  }
  ~FakeExecutor() override { cancel_all(); }
  std::string name() const override { return "fake"; }
  int slots() const override { return jobs_; }
  int in_flight() const override {
    std::lock_guard<std::mutex> l(m_);
    return static_cast<int>(threads_.size());
  }
  std::string describe(const RunRequest& r) const override {
    std::string s = "fake " + r.scenario;
    for (const auto& o : r.overrides) s += " --set " + o;
    return s;
  }
  std::string submit(const RunRequest& r) override {
    std::lock_guard<std::mutex> l(m_);
    threads_[r.run_id] = std::thread([this, r] { work(r); });
    return "fake:" + std::to_string(r.run_id);
  }
  bool adopt(const RunRequest&, const std::string&) override { return false; }
  std::vector<RunCompletion> wait(double timeout_s) override {
    std::unique_lock<std::mutex> l(m_);
    cv_.wait_for(l, std::chrono::duration<double>(timeout_s), [&] { return !done_.empty(); });
    std::vector<RunCompletion> out;
    out.swap(done_);
    for (const auto& c : out) {
      auto it = threads_.find(c.run_id);
      if (it != threads_.end()) {
        it->second.join();
        threads_.erase(it);
      }
    }
    return out;
  }
  void cancel(std::int64_t) override {}
  void cancel_all() override {
    std::map<std::int64_t, std::thread> t;
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
      t.swap(threads_);
    }
    cv_stop_.notify_all();
    for (auto& [id, th] : t) th.join();
    std::lock_guard<std::mutex> l(m_);
    done_.clear();
  }

 private:
  void work(RunRequest r) {
    const auto t0 = std::chrono::steady_clock::now();
    {
      std::unique_lock<std::mutex> l(m_);
      if (cv_stop_.wait_for(l, std::chrono::duration<double>(seconds_), [&] { return stop_; })) return;
    }
    std::map<std::string, std::string> kv;
    for (const auto& o : r.overrides) {
      const auto eq = o.find('=');
      if (eq != std::string::npos) kv[o.substr(0, eq)] = o.substr(eq + 1);
    }
    auto q = [&](const char* k, const units::QuantityKind& kind) {
      return kv.count(k) ? units::parse_quantity(kv[k], kind) : 0.0;
    };
    const std::string wall = kv["wall.type"];
    const double v = q("velocity", units::kinds::speed), m = q("projectile.mass", units::kinds::mass_per_length),
                 hd = q("shield.thickness", units::kinds::length);
    const double gain = FakeLaw::refinement(kv["resolution"], refine_gain_);
    const double e = FakeLaw::e_max(v, m, hd) * gain, impulse = FakeLaw::i_max(v, m, hd) * gain;
    const bool fail = r.attempt < fail_attempts_;
    std::error_code ec;
    fs::remove_all(r.run_dir, ec);
    fs::create_directories(r.run_dir, ec);
    {
      char buf[640];
      std::string outcome;
      if (wall != "none" && !wall.empty()) {
        outcome = e > FakeLaw::e_max_b(wall, q("wall.thickness", units::kinds::length)) ? "P" : "NP";
        outcome = ", \"outcome\": \"" + outcome + "\"";
      }
      std::snprintf(buf, sizeof buf,
                    "{\"whipple_version\": \"fake\", \"scenario\": \"fake\", \"status\": \"%s\", "
                    "\"message\": \"%s\", \"wall_seconds\": %.6f, \"e_max_J_per_m2\": %.17g, "
                    "\"e_max_x_m\": 0, \"i_max_N_s_per_m2\": %.17g, \"i_max_x_m\": 0, "
                    "\"end_reason\": \"end_time\"%s}\n",
                    fail ? "failed" : "completed", fail ? "synthetic failure" : "",
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), e,
                    impulse, outcome.c_str());
      const std::string tmp = r.run_dir + "/result.json.tmp";
      std::ofstream(tmp) << buf;
      fs::rename(tmp, r.run_dir + "/result.json", ec);
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    RunCompletion c{r.run_id, read_run_result(r.run_dir, fail ? 1 : 0, false, 0, wall_s)};
    std::lock_guard<std::mutex> l(m_);
    done_.push_back(std::move(c));
    cv_.notify_all();
  }

  int jobs_;
  double seconds_ = 0;
  int fail_attempts_ = 0;
  double refine_gain_ = 0;
  mutable std::mutex m_;
  std::condition_variable cv_, cv_stop_;
  bool stop_ = false;
  std::map<std::int64_t, std::thread> threads_;
  std::vector<RunCompletion> done_;
};

}  // namespace

std::unique_ptr<Executor> make_fake_executor(int jobs) { return std::make_unique<FakeExecutor>(jobs); }

std::unique_ptr<Executor> make_executor(const std::string& kind, int jobs, const std::string& whipple_binary,
                                        const SlurmOptions& slurm) {
  if (kind == "fake") return make_fake_executor(jobs);
  if (kind == "slurm") return make_slurm_executor(slurm, whipple_binary);
  return make_local_executor(jobs, whipple_binary);
}

}  // namespace whipple::study
