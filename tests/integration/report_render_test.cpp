// The report's pictures from real run output, and the page in a browser:
//  - debris-cloud pictures read back from a run's VTK frames (a real, tiny
//    `whipple simulate` run: an aluminium projectile on a two-ply Gr/Ep plate);
//  - the threshold-mass-against-velocity ballistic-limit curve;
//  - index.html opened in headless Chromium: every chart image is decoded and
//    laid out (skipped, with the reason, where Chromium is not installed;
//    failed instead where WHIPPLE_REQUIRE_CHROMIUM=1, as in CI).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "db/store.h"
#include "support/files.h"

namespace fs = std::filesystem;
using namespace whipple::db;

namespace {

const std::string kBin = WHIPPLE_BINARY;

using whipple::test_support::slurp;

int sh(const std::string& cmd) {
  const int raw = std::system(cmd.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

// A projectile of 1 × 1 mm (10 × 10 particles) on a 3 × 0.6 mm plate of two
// Gr/Ep plies (30 × 6 particles): 280 particles, two materials. Frames every
// 0.25 µs to 1 µs: five frames (t = 0, 0.25, 0.5, 0.75, 1 µs).
const char* kScenario = R"(scenario:
  name: cloud
  resolution: {spacing: 0.1 mm, h_over_dx: 1.2}
  time: {end: 1 us, output_every: 0.25 us}
  bodies:
    - name: projectile
      role: projectile
      material: aluminium
      x: [-0.5 mm, 0.5 mm]
      y: [0.05 mm, 1.05 mm]
      velocity: [0, -3 km/s]
    - name: plate
      role: wall
      x: [-1.5 mm, 1.5 mm]
      y: [-0.6 mm, 0 mm]
      layers:
        - {name: ply0, material: gr_ep, thickness: 0.3 mm, ply_angle: 0}
        - {name: ply90, material: gr_ep, thickness: 0.3 mm, ply_angle: 90}
)";
constexpr int kParticles = 100 + 180;

struct Fixture {
  fs::path dir;
  std::string db;
  std::int64_t fail_run = 0, safe_run = 0;

  Fixture() {
    dir = fs::temp_directory_path() / ("whipple_render_" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    db = (dir / "f.db").string();
    std::ofstream(dir / "cloud.yaml") << kScenario;
    // One real run; both bracketing runs of the series point at a copy of it.
    const fs::path run = dir / "run";
    EXPECT_EQ(sh(kBin + " simulate " + (dir / "cloud.yaml").string() + " --out " + run.string() +
                 " --quiet --threads 1 2>" + (dir / "sim.err").string()),
              0)
        << slurp(dir / "sim.err");
    fs::copy(run, dir / "run_np", fs::copy_options::recursive);
    fs::rename(run, dir / "run_p");

    Store s = Store::open(db, OpenMode::ReadWrite);
    StudyRecord st;
    st.name = "render";
    st.spec_hash = "cafe";
    st.spec_path = "render.yaml";
    st.spec_text = "study: {}";
    st.code_version = "test";
    const std::int64_t study = s.create_study(st);
    // A velocity series (S1) and two mass series at 3 and 5 km/s (S2, S3).
    struct Row {
      const char* key;
      const char* variable;
      double velocity, threshold, u;
      std::vector<std::pair<double, const char*>> runs;
    };
    const std::vector<Row> rows = {
        {"v", "velocity", 0, 3625, 125, {{3500, "NP"}, {3750, "P"}}},
        {"m3", "projectile_mass", 3000, 0.008, 0.001, {{0.007, "NP"}, {0.009, "P"}}},
        {"m5", "projectile_mass", 5000, 0.004, 0.0005, {{0.0035, "NP"}, {0.0045, "P"}}},
    };
    int ordinal = 1;
    for (const auto& row : rows) {
      SeriesRecord r;
      r.study_id = study;
      r.key = row.key;
      r.ordinal = ordinal++;
      r.kind = "threshold";
      r.wall_type = "1";
      r.wall_thickness_m = 16e-3;
      r.shield_thickness_m = 1.4e-3;
      r.variable = row.variable;
      if (row.velocity > 0) {
        r.velocity_m_per_s = row.velocity;
      } else {
        r.projectile_mass_kg_per_m = 0.011;
      }
      r.bracket_lo = r.bound_lo = row.runs.front().first;
      r.bracket_hi = r.bound_hi = row.runs.back().first;
      r.tolerance = 1;
      r.resolution = "coarse";
      // The paper's scenario: the design answer reads the wall's density from it.
      r.inputs_json = std::string("{\"scenario\": \"") + WHIPPLE_TEST_SOURCE_DIR +
                      "/templates/paper/wall.yaml\", \"set\": [\"wall.type=1\", \"wall.thickness=0.016m\", "
                      "\"resolution=coarse\"]}";
      const std::int64_t id = s.ensure_series(r);
      double e = 0.6e6;
      for (const auto& [value, outcome] : row.runs) {
        const bool p = std::string(outcome) == "P";
        const fs::path rd = row.variable == std::string("velocity") ? dir / (p ? "run_p" : "run_np")
                                                                    : dir / ("none_" + std::to_string(value));
        const RunRecord run = s.start_run(id, value, rd.string(), "host", "", "2026-01-01T00:00:00Z", st.spec_hash,
                                          "whipple simulate cloud.yaml");
        RunEnd end;
        end.completed = true;
        end.outcome = outcome;
        end.e_max = e;
        e += 0.1e6;
        end.wall_seconds = 1;
        end.code_version = "test";
        end.ended_at = "2026-01-01T00:01:00Z";
        end.result_path = (rd / "result.json").string();
        s.finish_run(run.id, end, 3);
        if (row.variable == std::string("velocity")) (p ? fail_run : safe_run) = run.id;
      }
      for (auto rec : s.series_of_study(study))
        if (rec.key == row.key) {
          rec.state = "converged";
          rec.threshold = row.threshold;
          rec.threshold_uncertainty = row.u;
          s.write_series_result(rec);
        }
    }
  }
  ~Fixture() { fs::remove_all(dir); }

  fs::path report() {
    const fs::path out = dir / "rep";
    EXPECT_EQ(sh(kBin + " report --db " + db + " --out " + out.string() +
                 " --threat velocity=3km/s,mass=0.11g/cm,shield=1.4mm >/dev/null 2>" +
                 (dir / "rep.err").string()),
              0)
        << slurp(dir / "rep.err");
    return out;
  }
};

// Data rows of each index block of a .dat (blocks separated by blank lines).
std::vector<int> block_rows(const fs::path& p) {
  std::ifstream f(p);
  std::vector<int> rows;
  std::string line;
  int blank = 0;
  bool started = false;
  while (std::getline(f, line)) {
    if (line.empty()) {
      ++blank;
      continue;
    }
    if (line[0] == '#') continue;
    if (!started || blank >= 2) rows.push_back(0);
    started = true;
    blank = 0;
    ++rows.back();
  }
  return rows;
}

}  // namespace

TEST(ReportRender, DebrisCloudPicturesComeFromTheRunsFrames) {
  Fixture f;
  const fs::path out = f.report();
  for (const std::int64_t id : {f.fail_run, f.safe_run}) {
    const std::string name = "cloud_run" + std::to_string(id);
    SCOPED_TRACE(name);
    for (const char* ext : {".png", ".svg", ".gp", ".dat"}) EXPECT_TRUE(fs::exists(out / (name + ext))) << ext;
    // Four of the five frames (the first, the last and two between), each
    // with every particle: the run is far smaller than the thinning limit,
    // and the x range (the debris' extent, at least ±20 mm) holds the plate.
    const std::vector<int> rows = block_rows(out / (name + ".dat"));
    EXPECT_EQ(rows, std::vector<int>(4, kParticles));
    const std::string dat = slurp(out / (name + ".dat"));
    // Frames land on the first step past each output time (0.2514, 0.7504 µs).
    for (const char* t : {"# t = 0 us", "# t = 0.25", "# t = 0.75", "# t = 1 us"})
      EXPECT_NE(dat.find(t), std::string::npos) << t;
    EXPECT_EQ(dat.find("# t = 0.50"), std::string::npos);
    // Coloured by material, named from result.json.
    const std::string gp = slurp(out / (name + ".gp"));
    EXPECT_NE(gp.find("title 'aluminium' noenhanced"), std::string::npos) << gp;
    EXPECT_NE(gp.find("title 'gr_ep' noenhanced"), std::string::npos) << gp;  // no subscript e
    EXPECT_NE(slurp(out / "index.html").find("src=\"" + name + ".png\""), std::string::npos);
  }
}

TEST(ReportRender, ThresholdMassAgainstVelocity) {
  Fixture f;
  const fs::path out = f.report();
  const std::vector<int> rows = block_rows(out / "threshold_mass_vs_velocity.dat");
  // One wall (Type 1, 16 mm): the two mass series and the velocity series.
  EXPECT_EQ(rows, std::vector<int>{3});
  const std::string dat = slurp(out / "threshold_mass_vs_velocity.dat");
  // In velocity order: 0.008 kg/m = 0.08 g/cm ± 0.01 at 3 km/s; the velocity
  // series' 3.625 ± 0.125 km/s at 0.011 kg/m = 0.11 g/cm; 0.04 ± 0.005 g/cm at 5 km/s.
  EXPECT_NE(dat.find("3 0.08 0 0.01\n3.625 0.11 0.125 0\n5 0.04 0 0.005\n"), std::string::npos) << dat;
  EXPECT_TRUE(fs::exists(out / "threshold_mass_vs_velocity.png"));
}

// Chromium loads the page from disk; a script added to a copy of the page
// records, once everything has loaded, how many of its images decoded
// (naturalWidth > 0) and were laid out with a height, and --dump-dom prints
// the document with that count. A screenshot is taken as well and checked to
// be a PNG of the window's size.
TEST(ReportRender, TheReportRendersInHeadlessChromium) {
  std::string browser;
  for (const char* b : {"chromium", "chromium-browser", "google-chrome"})
    if (sh(std::string("command -v ") + b + " >/dev/null 2>&1") == 0) {
      browser = b;
      break;
    }
  if (browser.empty()) {
    // CI requires the browser (WHIPPLE_REQUIRE_CHROMIUM=1, .ci/run): there a missing one fails.
    const char* req = std::getenv("WHIPPLE_REQUIRE_CHROMIUM");
    if (req && std::string(req) == "1") FAIL() << "Chromium is not installed and WHIPPLE_REQUIRE_CHROMIUM=1";
    GTEST_SKIP() << "Chromium is not installed (Debian package `chromium`; scripts/test installs it where it can)";
  }
  Fixture f;
  const fs::path out = f.report();
  std::string html = slurp(out / "index.html");
  const std::regex img("<img ");
  const long images = std::distance(std::sregex_iterator(html.begin(), html.end(), img), std::sregex_iterator());
  ASSERT_GE(images, 6);  // emax_S1..S3, emax_b, mass limit, profile?, two clouds
  const std::string probe =
      "<script>window.addEventListener('load',()=>{const a=[...document.images];"
      "const ok=a.filter(i=>i.complete&&i.naturalWidth>0&&i.getBoundingClientRect().height>50).length;"
      "document.body.setAttribute('data-images',a.length+'/'+ok);});</script>";
  html.replace(html.rfind("</body>"), 7, probe + "</body>");
  std::ofstream(out / "probe.html") << html;
  const std::string flags = " --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --no-first-run"
                            " --user-data-dir=" + (f.dir / "chrome-profile").string() +
                            " --virtual-time-budget=5000 ";
  const fs::path dom = f.dir / "dom.html", shot = f.dir / "shot.png";
  ASSERT_EQ(sh("timeout 120 " + browser + flags + "--dump-dom file://" + (out / "probe.html").string() + " >" +
               dom.string() + " 2>/dev/null"),
            0);
  const std::string dumped = slurp(dom);
  const std::string expect = "data-images=\"" + std::to_string(images) + "/" + std::to_string(images) + "\"";
  EXPECT_NE(dumped.find(expect), std::string::npos) << "expected " << expect << " in the rendered DOM";
  EXPECT_NE(dumped.find("Ballistic-limit report: render"), std::string::npos);

  // The design answer comes first and answers: the velocity limit at 16 mm
  // (3.625 km/s) is above the threat's 3 km/s, so at most 16 mm, 25.6 kg/m²
  // (Gr/Ep, 1600 kg/m³).
  const std::size_t answer = dumped.find("<h2>Design answer</h2>"), series = dumped.find("<h2>Series</h2>");
  ASSERT_NE(answer, std::string::npos);
  EXPECT_LT(answer, series);
  EXPECT_NE(dumped.find("≤ 16 mm", answer), std::string::npos);
  EXPECT_LT(dumped.find("≤ 16 mm", answer), series);
  EXPECT_NE(dumped.find("≤ 25.6 kg/m²", answer), std::string::npos);
  // No chart without information: every chart on the page has at least two x values.
  const std::regex src("<img src=\"([^\"]+)\\.png\"");
  for (auto it = std::sregex_iterator(dumped.begin(), dumped.end(), src); it != std::sregex_iterator(); ++it) {
    std::ifstream dat(out / ((*it)[1].str() + ".dat"));
    std::set<std::string> xs;
    for (std::string line; std::getline(dat, line);)
      if (!line.empty() && line[0] != '#') xs.insert(line.substr(0, line.find(' ')));
    EXPECT_GE(xs.size(), 2u) << (*it)[1].str() << " is drawn with one x value";
  }
  // Every "value ± uncertainty" of the page follows the rounding rule: the
  // uncertainty has one significant digit, or two with a leading 1, and the
  // value stops at the same decimal place.
  const std::regex pm(R"(([-0-9.]+) ± ([0-9.]+))");
  int checked = 0;
  for (auto it = std::sregex_iterator(dumped.begin(), dumped.end(), pm); it != std::sregex_iterator(); ++it) {
    const std::string v = (*it)[1], u = (*it)[2];
    auto decimals = [](const std::string& x) {
      const auto dot = x.find('.');
      return dot == std::string::npos ? 0 : static_cast<int>(x.size() - dot - 1);
    };
    std::string digits;
    for (char c : u)
      if (c != '.' && !(digits.empty() && c == '0')) digits += c;
    EXPECT_EQ(decimals(v), decimals(u)) << v << " ± " << u;
    EXPECT_TRUE(digits.size() == 1 || (digits.size() == 2 && (digits[0] == '1' || digits == "10")))
        << v << " ± " << u;
    ++checked;
  }
  EXPECT_GE(checked, 3);  // the three thresholds at least

  ASSERT_EQ(sh("timeout 120 " + browser + flags + "--window-size=1200,2400 --screenshot=" + shot.string() +
               " file://" + (out / "index.html").string() + " >/dev/null 2>&1"),
            0);
  const std::string png = slurp(shot);
  ASSERT_GE(png.size(), 24u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  auto be32 = [&](std::size_t at) {
    return (std::uint32_t(std::uint8_t(png[at])) << 24) | (std::uint32_t(std::uint8_t(png[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(png[at + 2])) << 8) | std::uint32_t(std::uint8_t(png[at + 3]));
  };
  EXPECT_EQ(be32(16), 1200u);
  EXPECT_EQ(be32(20), 2400u);
  // A page of text and charts compresses far worse than a blank one (a blank
  // 1200 × 2400 PNG is a few kB).
  EXPECT_GT(png.size(), 100000u);
  if (const char* keep = std::getenv("WHIPPLE_KEEP_SCREENSHOT")) fs::copy_file(shot, keep, fs::copy_options::overwrite_existing);

  // One folder, anywhere: copied elsewhere, the page and its PDF are whole.
  const fs::path moved = f.dir / "elsewhere" / "rep";
  fs::create_directories(moved.parent_path());
  fs::copy(out, moved, fs::copy_options::recursive);
  fs::remove_all(out);
  const fs::path pdf_out = f.dir / "with-pdf";
  ASSERT_EQ(sh(kBin + " report --db " + f.db + " --out " + pdf_out.string() + " --pdf >/dev/null 2>&1"), 0);
  const std::string pdf = slurp(pdf_out / "report.pdf");
  ASSERT_GE(pdf.size(), 1000u);
  EXPECT_EQ(pdf.substr(0, 5), "%PDF-");
  const std::string moved_html = slurp(moved / "index.html");
  const std::regex link(R"re((?:href|src)="([^"]*)")re");
  int links = 0;
  for (auto it = std::sregex_iterator(moved_html.begin(), moved_html.end(), link); it != std::sregex_iterator(); ++it, ++links)
    EXPECT_TRUE(fs::exists(moved / (*it)[1].str())) << "broken after the move: " << (*it)[1].str();
  EXPECT_GE(links, images);
  // Without Chromium, --pdf says so, exits 2 and writes nothing.
  const fs::path none = f.dir / "no-browser";
  EXPECT_EQ(sh("env PATH=/nonexistent " + kBin + " report --db " + f.db + " --out " + none.string() + " --pdf 2>" +
               (f.dir / "pdf.err").string()),
            2);
  EXPECT_NE(slurp(f.dir / "pdf.err").find("headless Chromium, which is not installed"), std::string::npos);
  EXPECT_FALSE(fs::exists(none));
}
