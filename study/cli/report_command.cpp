#include "study/cli/report_command.h"

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include <cmath>

#include "solver/output/run_summary.h"
#include "study/input/paper_io.h"
#include "study/search/planner.h"
#include "study/search/predict.h"
#include "study/input/scenario_io.h"
#include "study/input/study_spec.h"
#include "study/input/units.h"

namespace whipple::study {

reports::Threat parse_threat(const std::string& text) {
  reports::Threat t;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string part = text.substr(start, end - start);
    const std::size_t eq = part.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument("`" + part + "` is not key=value (keys: velocity, mass, shield)");
    const std::string key = part.substr(0, eq), value = part.substr(eq + 1);
    try {
      if (key == "velocity") t.velocity_m_per_s = units::parse_quantity(value, units::kinds::speed);
      else if (key == "mass") t.projectile_mass_kg_per_m = units::parse_quantity(value, units::kinds::mass_per_length);
      else if (key == "shield") t.shield_thickness_m = units::parse_quantity(value, units::kinds::length);
      else throw std::invalid_argument("unknown key `" + key + "` (expected velocity, mass or shield)");
    } catch (const units::UnitError& e) {
      throw std::invalid_argument(key + ": " + e.what());
    }
    start = end + 1;
  }
  return t;
}

// The mean density of a series' rear wall, its layers weighted by thickness,
// read from the series' own scenario and options (nullopt where the scenario
// cannot be read again or has no layered wall).
std::optional<double> wall_density(const db::SeriesRecord& rec) {
  const StoredInputs in = stored_inputs(rec);
  if (in.scenario.empty() || rec.wall_type == kNoWall) return std::nullopt;
  try {
    register_paper_kind();
    std::vector<std::string> ov = run_overrides(in.spec, NAN);
    const LoadedScenario s = load_scenario(in.scenario, ov);
    for (const auto& b : s.spec.bodies) {
      if (b.role != solver::BodyRole::Wall || b.layers.empty()) continue;
      double mass = 0, thickness = 0;
      for (const auto& l : b.layers) {
        mass += s.spec.materials.at(l.material).eos.rho0 * l.thickness;
        thickness += l.thickness;
      }
      if (thickness > 0) return mass / thickness;
    }
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

// The headless Chromium that prints the PDF, or "" (Debian's `chromium`).
std::string find_chromium() {
  for (const char* b : {"chromium", "chromium-browser", "google-chrome"})
    if (std::system((std::string("command -v ") + b + " >/dev/null 2>&1").c_str()) == 0) return b;
  return "";
}

// index.html printed by headless Chromium into report.pdf beside it.
void print_pdf(const std::string& browser, const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path d = fs::absolute(dir);
  const fs::path profile = fs::temp_directory_path() / ("whipple-pdf-" + std::to_string(::getpid()));
  const std::string cmd = "timeout 300 " + browser +
                          " --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --no-first-run"
                          " --user-data-dir='" + profile.string() + "' --virtual-time-budget=5000 --no-pdf-header-footer"
                          " --print-to-pdf='" + (d / "report.pdf").string() + "' 'file://" +
                          (d / "index.html").string() + "' >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  std::error_code ec;
  fs::remove_all(profile, ec);
  if (rc != 0 || !fs::exists(d / "report.pdf"))
    throw std::runtime_error("headless Chromium could not print " + (d / "index.html").string() + " to PDF");
}

// The lines of the design answer that the threat's debris-only runs predict
// (study/search/predict): one per wall with a band, for each debris-only run whose
// impact matches the threat where the threat sets it.
std::vector<std::string> threat_predictions(const std::string& db_path, const db::StudyRecord& st,
                                            const reports::Threat& t) {
  std::vector<std::string> out;
  try {
    db::Store store = db::Store::open(db_path, db::OpenMode::ReadOnly);
    const auto series = store.series_of_study(st.id);
    std::vector<std::vector<db::RunRecord>> runs;
    for (const auto& s : series) runs.push_back(store.runs_of_series(s.id));
    const PredictionSet p = predict(series, runs);
    auto matches = [](const std::optional<double>& given, const std::optional<double>& x) {
      return !given || (x && std::abs(*given - *x) <= 1e-3 * std::abs(*given));
    };
    for (const auto& x : p.predictions) {
      if (!matches(t.velocity_m_per_s, x.impact.velocity) || !matches(t.projectile_mass_kg_per_m, x.impact.projectile_mass) ||
          !matches(t.shield_thickness_m, x.impact.shield_thickness))
        continue;
      const bool e = x.limit->metric == db::Metric::EMax;
      const double k = e ? 1e-6 : 1e-3;
      char b[256];
      std::snprintf(b, sizeof b, "%s: %s (debris-only %s %.3g %s; the wall's band %.3g to %.3g)", x.limit->title.c_str(),
                    x.predicted.c_str(), e ? "Ê_max" : "Î_max", *x.load * k, e ? "MJ/m²" : "kN s/m²",
                    x.limit->safe_load * k, x.limit->fail_load * k);
      out.push_back(b + (x.actual ? "; its full run: " + *x.actual : std::string()));
    }
  } catch (const std::exception&) {
  }
  return out;
}

void register_report(CLI::App& app) {
  struct O {
    std::string db = "whipple.db", study, out, threat, compare;
    bool pdf = false;
  };
  auto o = std::make_shared<O>();
  CLI::App* cmd = app.add_subcommand(
      "report", "Design charts (gnuplot PNG + SVG with scripts and data), CSV tables, index.html and "
                "report.md of a study. Read-only on the store.");
  cmd->add_option("--db", o->db, "SQLite database (default: whipple.db)");
  cmd->add_option("--study", o->study, "The study (default: the only current one)");
  cmd->add_option("--out", o->out, "Directory to write (replaced as a whole when complete)")->required();
  cmd->add_option("--threat", o->threat,
                  "Design answer for this impact: velocity=7km/s,mass=0.11g/cm,shield=1.4mm (any subset); "
                  "default: the study file's `threat:`");
  cmd->add_option("--compare", o->compare,
                  "Another study of the store, set side by side with this one series by series (docs/reports.md)");
  cmd->add_flag("--pdf", o->pdf, "Also print the page to DIR/report.pdf with headless Chromium (Debian package chromium)");
  cmd->callback([o]() {
    reports::ReportOptions opt;
    opt.db_path = o->db;
    opt.study = o->study;
    opt.out_dir = o->out;
    opt.compare_study = o->compare;
    opt.generator_version = solver::output::version_string();
    opt.study_threat = [](const db::StudyRecord& st) -> std::optional<reports::Threat> {
      const auto t = stored_threat(st.spec_text, st.spec_path);
      if (!t) return std::nullopt;
      return reports::Threat{t->velocity, t->projectile_mass, t->shield_thickness};
    };
    opt.wall_density = wall_density;
    opt.threat_predictions = [db = o->db](const db::StudyRecord& st, const reports::Threat& t) {
      return threat_predictions(db, st, t);
    };
    try {
      if (!o->threat.empty()) opt.threat = parse_threat(o->threat);
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "whipple: error: --threat: %s\n", e.what());
      throw CLI::RuntimeError(2);
    }
    std::string browser;
    if (o->pdf && (browser = find_chromium()).empty()) {
      std::fprintf(stderr, "whipple: error: --pdf prints the report with headless Chromium, which is not installed "
                           "(Debian: apt-get install chromium); nothing was written\n");
      throw CLI::RuntimeError(2);
    }
    try {
      reports::write_report(opt);
      if (o->pdf) print_pdf(browser, o->out);
    } catch (const reports::ReportError& e) {
      std::fprintf(stderr, "whipple: error: %s\n", e.what());
      throw CLI::RuntimeError(2);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "whipple: error: report: %s\n", e.what());
      throw CLI::RuntimeError(1);
    }
    std::printf("report written to %s%s\n", o->out.c_str(), o->pdf ? " (and report.pdf)" : "");
  });
}

}  // namespace whipple::study
