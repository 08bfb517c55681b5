#pragma once
// Design charts and reports of one study (docs/reports.md): the data behind
// the paper's Figures 5-7, threshold curves, fluence profiles and a design
// answer, written as gnuplot scripts + data, PNG + SVG, CSV tables, an HTML
// page and a Markdown report. Reads the store only through db/.
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "db/limits.h"
#include "db/store.h"

namespace whipple::reports {

// Bad input or an unusable environment (no gnuplot, no study): exit status 2,
// nothing written.
class ReportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A threat to answer: the impact, everything in SI. Unset entries are not
// constrained (a series matches whatever it fixes there).
struct Threat {
  std::optional<double> velocity_m_per_s;
  std::optional<double> projectile_mass_kg_per_m;
  std::optional<double> shield_thickness_m;
};

struct ReportOptions {
  std::string db_path;
  std::string study;            // empty: the only current study
  std::string out_dir;
  std::optional<Threat> threat;  // given: this; else the study's own (study_threat)
  std::string compare_study;    // another study of the store, set side by side ("" : none)
  std::string generator_version;  // the whipple that writes the report
  // The threat a study file names (`threat:`), from its stored record.
  std::function<std::optional<Threat>(const db::StudyRecord&)> study_threat;
  // What the threat's debris-only run predicts on each wall that has a band
  // of debris-only load (docs/studies.md "Predicting from debris-only runs"),
  // one line per wall; empty where the study has no debris-only run of it.
  std::function<std::vector<std::string>(const db::StudyRecord&, const Threat&)> threat_predictions;
  // The mean density of a series' rear wall (kg/m³, its layers by thickness),
  // for the areal mass of the design answer; nullopt where unknown.
  std::function<std::optional<double>(const db::SeriesRecord&)> wall_density;
};

// --- the numbers of a series, derived from its runs -------------------------
// Ê_max,b and Î_max,b by the separation rule of db/limits.h (the midpoint
// between the smallest value of the failing runs and the largest of the safe
// runs, half the gap its uncertainty, overlap where the metric does not
// separate them; the paper's section 4, Figure 6). Failing: P, and SP when
// the series counts SP as failure.
struct SeriesSummary {
  db::SeriesRecord rec;
  std::vector<db::RunRecord> runs;          // completed runs, by value
  db::Separation e_max_b, i_max_b;
  std::optional<db::RunRecord> min_fail_run, max_safe_run;  // the runs that define Ê_max,b
  std::vector<db::RunRecord> checks;        // its resolution check runs
  db::ResolutionCheck check;
};
SeriesSummary summarise(const db::SeriesRecord& s, const std::vector<db::RunRecord>& runs,
                        const std::vector<db::RunRecord>& checks = {});

// --- the design answer -----------------------------------------------------
struct DesignAnswer {
  std::string wall_type;
  bool covered = false;
  double thickness_m = 0, uncertainty_m = 0;
  std::optional<double> density_kg_per_m3;  // the wall's mean density: areal mass = density × thickness
  bool upper_bound = false;  // the thinnest wall studied already holds: at most thickness_m
  std::string how;   // which series it came from, or why it is not covered
};
// For each wall type, the smallest wall thickness that the threat does not
// perforate: straight from a wall-thickness series of this impact, or
// interpolated linearly in wall thickness between the limits of series that
// search the impact's velocity, mass or shield thickness.
std::vector<DesignAnswer> design_answers(const std::vector<SeriesSummary>& series, const Threat& t);

// Writes the whole report; throws ReportError (exit 2) before writing
// anything when gnuplot is missing, the store has no study or the study is
// unknown. Writes into a sibling temporary directory and renames it into
// place, so a failure leaves DIR as it was.
void write_report(const ReportOptions& opt);

// Fluence profile of a run's result.json: x (m) and Ê (J/m²); empty if the
// file is absent or has none.
// A run's Ê(x): the profile averaged over the sensor's averaging width when
// result.json has it (the curve whose maximum is Ê_max), else the bins.
struct Profile {
  std::vector<double> x_m, e_J_per_m2;
  double averaging_width_m = 0;  // 0: the bins themselves
};
Profile read_profile(const std::string& result_path);

}  // namespace whipple::reports
