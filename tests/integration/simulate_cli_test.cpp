// `whipple simulate` end to end on a tiny impact (280 particles, 1 µs): the
// exit status, result.json's balances, the VTK series (.pvd lists every
// frame, each .vtu is complete), overrides, and the failure path.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const char* kTiny = R"(scenario:
  name: tiny
  resolution: {spacing: 0.1 mm, h_over_dx: 1.2}
  time: {end: 1 us, output_every: 0.25 us}
  bodies:
    - name: projectile
      role: projectile
      material: aluminium
      x: [-0.5 mm, 0.5 mm]
      y: [0.05 mm, 1.05 mm]
      velocity: [0, -1 km/s]
    - name: shield
      role: shield
      material: aluminium
      x: [-1.5 mm, 1.5 mm]
      y: [-0.6 mm, 0 mm]
)";

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class SimulateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/whipple_simulate_XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
    // The materials default to the source tree's templates/materials.yaml.
    std::ofstream(dir_ / "tiny.yaml") << kTiny;
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs whipple with `args`; returns its exit status, stderr in err_.
  int run(const std::string& args) {
    const std::string cmd = std::string(WHIPPLE_BINARY) + " " + args + " 2> " + (dir_ / "stderr.txt").string();
    const int raw = std::system(cmd.c_str());
    err_ = read_file(dir_ / "stderr.txt");
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  }

  fs::path dir_;
  std::string err_;
};

// The number after `"key":` (keys used here are unique in result.json).
double json_number(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\": (-?[0-9.eE+-]+)");
  std::smatch m;
  if (!std::regex_search(json, m, re)) {
    ADD_FAILURE() << "no number for " << key;
    return NAN;
  }
  return std::stod(m[1]);
}

std::string json_string(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\": \"([^\"]*)\"");
  std::smatch m;
  if (!std::regex_search(json, m, re)) return "<missing>";
  return m[1];
}

// A strict JSON syntax check (RFC 8259 grammar, no extensions): result.json
// must load in any JSON reader.
class JsonSyntax {
 public:
  explicit JsonSyntax(const std::string& s) : s_(s) {}
  bool valid() {
    ws();
    if (!value()) return false;
    ws();
    return i_ == s_.size();
  }

 private:
  void ws() { while (i_ < s_.size() && std::strchr(" \t\r\n", s_[i_]) && s_[i_]) ++i_; }
  bool lit(const char* w) {
    const std::size_t n = std::strlen(w);
    if (s_.compare(i_, n, w) != 0) return false;
    i_ += n;
    return true;
  }
  bool string() {
    if (i_ >= s_.size() || s_[i_] != '"') return false;
    for (++i_; i_ < s_.size(); ++i_) {
      const unsigned char c = s_[i_];
      if (c == '"') { ++i_; return true; }
      if (c < 0x20) return false;
      if (c == '\\') {
        if (++i_ >= s_.size() || !std::strchr("\"\\/bfnrtu", s_[i_])) return false;
      }
    }
    return false;
  }
  bool number() {
    static const std::regex re(R"(-?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?)");
    std::smatch m;
    const std::string rest = s_.substr(i_, 40);
    if (!std::regex_search(rest, m, re, std::regex_constants::match_continuous)) return false;
    i_ += m.length(0);
    return true;
  }
  bool value() {
    if (i_ >= s_.size()) return false;
    const char c = s_[i_];
    if (c == '{' || c == '[') {
      const char close = c == '{' ? '}' : ']';
      ++i_;
      ws();
      if (i_ < s_.size() && s_[i_] == close) { ++i_; return true; }
      for (;;) {
        ws();
        if (c == '{') {
          if (!string()) return false;
          ws();
          if (i_ >= s_.size() || s_[i_++] != ':') return false;
          ws();
        }
        if (!value()) return false;
        ws();
        if (i_ < s_.size() && s_[i_] == ',') { ++i_; continue; }
        if (i_ < s_.size() && s_[i_] == close) { ++i_; return true; }
        return false;
      }
    }
    if (c == '"') return string();
    return lit("true") || lit("false") || lit("null") || number();
  }
  const std::string& s_;
  std::size_t i_ = 0;
};

struct PvdEntry {
  double time;
  std::string file;
};

std::vector<PvdEntry> read_pvd(const fs::path& p) {
  const std::string text = read_file(p);
  const std::regex re(R"re(<DataSet timestep="([^"]+)" group="" part="0" file="([^"]+)"/>)re");
  std::vector<PvdEntry> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it)
    out.push_back({std::stod((*it)[1]), (*it)[2]});
  return out;
}

// Checks one .vtu: the appended block holds exactly the arrays the header
// declares (each a UInt64 byte count and that many bytes) for n points.
// Returns n.
long check_vtu(const fs::path& p) {
  const std::string text = read_file(p);
  std::smatch m;
  EXPECT_TRUE(std::regex_search(text, m, std::regex(R"re(NumberOfPoints="([0-9]+)")re"))) << p;
  const long n = std::stol(m[1]);
  const std::size_t start = text.find("<AppendedData encoding=\"raw\">");
  EXPECT_NE(start, std::string::npos);
  const std::size_t underscore = text.find('_', start);
  std::size_t pos = underscore + 1;
  const std::string header = text.substr(0, start);
  const std::regex array_re(R"re(<DataArray type="(Float64|Int32|Int64|UInt8)" Name="([a-z_]+)"( NumberOfComponents="([36])")? format="appended" offset="([0-9]+)"/>)re");
  int arrays = 0;
  bool saw_velocity = false, saw_von_mises = false, saw_damage = false;
  for (auto it = std::sregex_iterator(header.begin(), header.end(), array_re); it != std::sregex_iterator(); ++it) {
    const std::string type = (*it)[1];
    const std::size_t width = type == "Float64" || type == "Int64" ? 8 : type == "Int32" ? 4 : 1;
    const std::size_t comps = (*it)[3].matched ? std::stoul((*it)[4]) : 1;
    EXPECT_EQ(std::stoul((*it)[5]), pos - underscore - 1) << (*it)[2];  // offsets in order
    std::uint64_t bytes = 0;
    std::memcpy(&bytes, text.data() + pos, sizeof bytes);
    EXPECT_EQ(bytes, width * comps * static_cast<std::size_t>(n)) << (*it)[2];
    pos += sizeof bytes + bytes;
    saw_velocity |= (*it)[2] == "velocity";
    saw_von_mises |= (*it)[2] == "von_mises";
    saw_damage |= (*it)[2] == "damage";
    ++arrays;
  }
  // 15 point-data arrays, the points, and the three cell arrays.
  EXPECT_EQ(arrays, 19) << p;
  EXPECT_TRUE(saw_velocity && saw_von_mises && saw_damage);
  EXPECT_EQ(text.substr(pos), "\n  </AppendedData>\n</VTKFile>\n") << p;
  return n;
}

}  // namespace

TEST_F(SimulateCli, RunsAndWritesBalancedResultAndFrames) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(run("simulate " + (dir_ / "tiny.yaml").string() + " --out " + out.string() + " --threads 1 --quiet"), 0)
      << err_;
  const std::string json = read_file(out / "result.json");
  EXPECT_TRUE(JsonSyntax(json).valid()) << json;
  EXPECT_FALSE(JsonSyntax(json.substr(0, json.size() - 3)).valid());  // the check can fail
  EXPECT_EQ(json_string(json, "status"), "completed");
  EXPECT_EQ(json_string(json, "scenario"), "tiny");
  EXPECT_EQ(json_string(json, "message"), "");
  EXPECT_DOUBLE_EQ(json_number(json, "end_time_s"), 1e-6);
  EXPECT_GT(json_number(json, "steps"), 50);

  // 1 mm x 1 mm + 3 mm x 0.6 mm at 0.1 mm: 100 + 180 particles.
  EXPECT_EQ(json_number(json, "initial"), 280);
  EXPECT_EQ(json_number(json, "final"), 280);
  // Particle masses never change: the mass balance is exact up to the order
  // of summation (reordering by cell), ρ0 Δx² × 280 = 2785 × 1e-8 × 280.
  const double m0 = json_number(json, "mass_initial"), m1 = json_number(json, "mass_final");
  EXPECT_NEAR(m0, 2785 * 1e-8 * 280, 1e-15);
  EXPECT_NEAR(m1, m0, 1e-14 * m0);
  // Pair forces are antisymmetric: momentum is conserved to round-off.
  // Initial p_y = m_projectile × v = (2785 × 1e-6) × (−1000) = −2.785 kg m/s per m.
  const double py0 = json_number(json, "momentum_y_initial"), py1 = json_number(json, "momentum_y_final");
  EXPECT_NEAR(py0, -2.785, 1e-12);
  EXPECT_NEAR(py1, py0, 1e-9 * std::abs(py0));
  // Total energy: ½ m v² = ½ × 2.785e-3 × 1e6 = 1392.5 J/m at the start. The
  // scheme conserves it to its time-integration error; about half of it is
  // internal energy at the end, so losing the internal energy (or the work
  // of the viscosity) would show as an error of tens of percent.
  EXPECT_NEAR(json_number(json, "energy_initial"), 1392.5, 1e-9);
  EXPECT_LT(std::abs(json_number(json, "energy_relative_error")), 2e-3);
  EXPECT_GT(json_number(json, "internal_energy_final"), 0.2 * 1392.5);
  EXPECT_GT(json_number(json, "particle_updates_per_second"), 0);

  // Frames every 0.25 µs: t = 0 then the first step past 0.25, 0.5, 0.75 µs,
  // and the last state at 1 µs.
  const std::vector<PvdEntry> frames = read_pvd(out / "particles.pvd");
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_EQ(frames.front().time, 0.0);
  EXPECT_DOUBLE_EQ(frames.back().time, 1e-6);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "frames/frame_%05zu.vtu", k);
    EXPECT_EQ(frames[k].file, name);
    if (k > 0) {
      EXPECT_GT(frames[k].time, frames[k - 1].time);
      EXPECT_GE(frames[k].time, 0.25e-6 * static_cast<double>(k) * (1 - 1e-12));
    }
    EXPECT_EQ(check_vtu(out / frames[k].file), 280);
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(out / "frames"), fs::directory_iterator()), 5);
}

TEST_F(SimulateCli, OverridesReachTheRun) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(run("simulate " + (dir_ / "tiny.yaml").string() + " --out " + out.string() +
                " --threads 1 -q --set time.end=0.3us --set 'bodies.projectile.velocity=[0 m/s, -0.5 km/s]'"),
            0)
      << err_;
  const std::string json = read_file(out / "result.json");
  EXPECT_DOUBLE_EQ(json_number(json, "end_time_s"), 0.3e-6);
  // ½ × 2.785e-3 kg/m × (500 m/s)² = 348.125 J/m.
  EXPECT_NEAR(json_number(json, "energy_initial"), 348.125, 1e-9);
  EXPECT_NE(json.find("\"time.end=0.3us\""), std::string::npos);
}

// --fingerprint prints what result.json records for the same inputs, and
// runs nothing; another --set value is another computation.
TEST_F(SimulateCli, TheFingerprintIsTheOneTheRunRecords) {
  const fs::path out = dir_ / "out";
  const std::string scenario = (dir_ / "tiny.yaml").string(), set = " --set time.end=0.3us";
  const std::string print = (dir_ / "fingerprint.txt").string();
  ASSERT_EQ(run("simulate " + scenario + set + " --fingerprint > " + print), 0) << err_;
  std::string fingerprint = read_file(print);
  ASSERT_FALSE(fingerprint.empty());
  fingerprint.pop_back();  // the newline
  EXPECT_TRUE(std::regex_match(fingerprint, std::regex("[0-9a-f]{64}"))) << fingerprint;  // a SHA-256
  EXPECT_FALSE(fs::exists(out));
  ASSERT_EQ(run("simulate " + scenario + " --out " + out.string() + " --threads 1 -q" + set), 0) << err_;
  EXPECT_EQ(json_string(read_file(out / "result.json"), "fingerprint"), fingerprint);
  ASSERT_EQ(run("simulate " + scenario + " --set time.end=0.31us --fingerprint > " + print), 0) << err_;
  EXPECT_NE(read_file(print), fingerprint + "\n");
}

TEST_F(SimulateCli, RerunIntoTheSameDirectoryReplacesTheOldSeries) {
  const fs::path out = dir_ / "out";
  const std::string base = "simulate " + (dir_ / "tiny.yaml").string() + " --out " + out.string() + " --threads 1 -q";
  ASSERT_EQ(run(base), 0) << err_;
  ASSERT_EQ(run(base + " --set time.end=0.3us"), 0) << err_;
  // 0, 0.25 µs and the end: three frames, none left from the longer run.
  EXPECT_EQ(read_pvd(out / "particles.pvd").size(), 3u);
  EXPECT_EQ(std::distance(fs::directory_iterator(out / "frames"), fs::directory_iterator()), 3);
}

TEST_F(SimulateCli, NonFiniteStateFailsWithStatusOneAndKeepsFrames) {
  // 1e300 km/s squares to infinity in the first step: a non-finite state.
  const fs::path out = dir_ / "out";
  EXPECT_EQ(run("simulate " + (dir_ / "tiny.yaml").string() + " --out " + out.string() +
                " --threads 1 -q --set 'bodies.projectile.velocity=[0, -1e300 km/s]'"),
            1);
  EXPECT_NE(err_.find("non-finite"), std::string::npos) << err_;
  const std::string json = read_file(out / "result.json");
  EXPECT_TRUE(JsonSyntax(json).valid()) << json;  // non-finite numbers are written as null
  EXPECT_EQ(json_string(json, "status"), "failed");
  EXPECT_NE(json_string(json, "message").find("non-finite"), std::string::npos) << json;
  const auto frames = read_pvd(out / "particles.pvd");
  ASSERT_GE(frames.size(), 1u);  // the initial state was written before the failure
  EXPECT_TRUE(fs::exists(out / frames[0].file));
}

TEST_F(SimulateCli, StepLimitFailsWithStatusOne) {
  const fs::path out = dir_ / "out";
  EXPECT_EQ(run("simulate " + (dir_ / "tiny.yaml").string() + " --out " + out.string() +
                " --threads 1 -q --set time.max_steps=3"),
            1);
  const std::string json = read_file(out / "result.json");
  EXPECT_EQ(json_string(json, "status"), "failed");
  EXPECT_EQ(json_number(json, "steps"), 3);
  EXPECT_NE(json_string(json, "message").find("step limit"), std::string::npos) << json;
}

// A failed run keeps its last checkpoint (docs/checkpoints.md): resumed, it
// runs again from there and fails at the same step. A small Courant factor
// so that the step limit comes before the end time.
TEST_F(SimulateCli, AFailedRunKeepsItsCheckpointAndResumingReproducesTheFailure) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(run("simulate " + (dir_ / "tiny.yaml").string() + " --out " + out.string() +
                " --threads 1 -q --checkpoint-every 1ms --set time.courant=0.01 --set time.max_steps=400"),
            1)
      << err_;
  EXPECT_EQ(json_string(read_file(out / "result.json"), "status"), "failed");
  ASSERT_TRUE(fs::exists(out / "checkpoint.bin")) << err_;
  EXPECT_NE(err_.find("the last checkpoint is kept"), std::string::npos) << err_;
  ASSERT_EQ(run("simulate --resume " + out.string() + " --threads 1 -q"), 1) << err_;
  const std::string json = read_file(out / "result.json");
  EXPECT_EQ(json_string(json, "status"), "failed");
  EXPECT_EQ(json_number(json, "steps"), 400);
  EXPECT_GT(json_number(json, "resumed_from_time_s"), 0.0) << json;
}

TEST_F(SimulateCli, HelpExplainsEveryOption) {
  EXPECT_EQ(run("simulate --help > " + (dir_ / "help.txt").string()), 0);
  const std::string help = read_file(dir_ / "help.txt");
  for (const char* opt : {"--out", "--set", "--threads", "--quiet", "SCENARIO", "Exit status"})
    EXPECT_NE(help.find(opt), std::string::npos) << opt << "\n" << help;
  EXPECT_EQ(run("--help > " + (dir_ / "help.txt").string()), 0);
  EXPECT_NE(read_file(dir_ / "help.txt").find("simulate"), std::string::npos);
}
