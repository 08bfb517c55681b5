#include "study/search/predict.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <ostream>

#include "study/search/planner.h"
#include "study/input/study_spec.h"

namespace whipple::study {

Impact impact_of(const db::SeriesRecord& s, double value) {
  Impact i{s.velocity_m_per_s, s.projectile_mass_kg_per_m, s.shield_thickness_m};
  if (s.variable == "velocity") i.velocity = value;
  else if (s.variable == "projectile_mass") i.projectile_mass = value;
  else if (s.variable == "shield_thickness") i.shield_thickness = value;
  return i;
}

namespace {
bool same(const std::optional<double>& a, const std::optional<double>& b) {
  if (!a || !b) return !a && !b;
  return std::abs(*a - *b) <= 1e-3 * std::max(std::abs(*a), std::abs(*b));
}
bool is_impact_variable(const std::string& v) {
  return v == "velocity" || v == "projectile_mass" || v == "shield_thickness";
}
std::string g4(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}
}  // namespace

bool same_impact(const Impact& a, const Impact& b) {
  return same(a.velocity, b.velocity) && same(a.projectile_mass, b.projectile_mass) &&
         same(a.shield_thickness, b.shield_thickness);
}

std::string impact_text(const Impact& i) {
  auto f = [](const std::optional<double>& x, double k, const char* u) { return x ? g4(*x * k) + " " + u : "?"; };
  return f(i.velocity, 1e-3, "km/s") + ", " + f(i.projectile_mass, 10.0, "g/cm") + ", " + f(i.shield_thickness, 1e3, "mm");
}

PredictionSet predict(const std::vector<db::SeriesRecord>& series, const std::vector<std::vector<db::RunRecord>>& runs) {
  PredictionSet out;
  // The debris-only runs: (impact, run) at each preset.
  struct Debris {
    Impact impact;
    const db::RunRecord* run;
    std::string resolution;
  };
  std::vector<Debris> debris;
  for (std::size_t k = 0; k < series.size(); ++k)
    if (series[k].wall_type == kNoWall)
      for (const auto& r : runs[k])
        if (r.state == "completed") debris.push_back({impact_of(series[k], r.value), &r, series[k].resolution});
  auto debris_run = [&](const Impact& i, const std::string& res) -> const db::RunRecord* {
    for (const auto& d : debris)
      if (d.resolution == res && same_impact(d.impact, i)) return d.run;
    return nullptr;
  };

  // Each wall's band, per metric, over its threshold series of an impact variable.
  struct Band {
    std::string title;
    std::optional<double> safe[2], fail[2];  // by metric: EMax, IMax
    std::vector<std::string> series;
    std::string resolution;
  };
  std::map<std::string, Band> bands;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    if (s.wall_type == kNoWall || s.kind != "threshold" || !is_impact_variable(s.variable)) continue;
    const bool above = search_settings(s).failure_side == FailureSide::Above;
    std::optional<double> safe_x, fail_x;  // the bracketing values
    for (const auto& r : runs[k]) {
      if (r.state != "completed" || r.outcome.empty()) continue;
      if (db::counts_as_failure(s, r.outcome)) {
        if (!fail_x || (above ? r.value < *fail_x : r.value > *fail_x)) fail_x = r.value;
      } else if (!safe_x || (above ? r.value > *safe_x : r.value < *safe_x)) {
        safe_x = r.value;
      }
    }
    if (!safe_x || !fail_x) continue;
    const std::string wall = wall_identity(s);
    Band& b = bands[wall];
    b.title = "wall " + s.wall_type + (s.wall_thickness_m ? ", " + g4(*s.wall_thickness_m * 1e3) + " mm" : "") + ", " +
              s.resolution;
    b.resolution = s.resolution;
    b.series.push_back(s.key);
    for (const auto& [x, is_fail] : {std::pair{*safe_x, false}, std::pair{*fail_x, true}}) {
      const Impact i = impact_of(s, x);
      const db::RunRecord* d = debris_run(i, s.resolution);
      if (!d) {
        out.missing.push_back({b.title, s.key, i});
        continue;
      }
      for (int m = 0; m < 2; ++m) {
        const auto v = db::metric_value(*d, m == 0 ? db::Metric::EMax : db::Metric::IMax);
        if (!v) continue;
        auto& slot = is_fail ? b.fail[m] : b.safe[m];
        slot = !slot ? *v : (is_fail ? std::min(*slot, *v) : std::max(*slot, *v));
      }
    }
  }
  for (const auto& [wall, b] : bands) {
    int chosen = -1;
    for (int m = 0; m < 2 && chosen < 0; ++m)
      if (b.safe[m] && b.fail[m] && *b.safe[m] < *b.fail[m]) chosen = m;
    if (chosen < 0 && b.safe[0] && b.fail[0]) chosen = 0;  // reported as not separating
    if (chosen < 0) continue;
    WallLimit l;
    l.wall = wall;
    l.title = b.title;
    l.metric = chosen == 0 ? db::Metric::EMax : db::Metric::IMax;
    l.safe_load = *b.safe[chosen];
    l.fail_load = *b.fail[chosen];
    l.series = b.series;
    out.limits.push_back(l);
  }

  // Every debris-only threat against every wall of its preset.
  for (const auto& l : out.limits) {
    const std::string res = bands[l.wall].resolution;
    for (const auto& d : debris) {
      if (d.resolution != res) continue;
      Prediction p;
      p.impact = d.impact;
      p.limit = &l;
      p.load = db::metric_value(*d.run, l.metric);
      if (!p.load) continue;
      if (!l.separates()) p.predicted = "within the band: run it";
      else if (*p.load >= l.fail_load) p.predicted = "P";  // as high as a load known to fail
      else if (*p.load <= l.safe_load) p.predicted = "not P";
      else p.predicted = "within the band: run it";
      // A full run of this threat on this wall, in any of its series.
      for (std::size_t k = 0; k < series.size() && !p.actual; ++k) {
        if (series[k].wall_type == kNoWall || wall_identity(series[k]) != l.wall) continue;
        for (const auto& r : runs[k])
          if (r.state == "completed" && !r.outcome.empty() && same_impact(impact_of(series[k], r.value), d.impact)) {
            p.actual = r.outcome;
            if (p.predicted == "P" || p.predicted == "not P")
              p.agrees = (p.predicted == "P") == db::counts_as_failure(series[k], r.outcome);
            break;
          }
      }
      out.predictions.push_back(p);
    }
  }
  return out;
}

void print_predictions(std::ostream& out, const PredictionSet& p) {
  auto load_text = [](db::Metric m, double v) {
    return m == db::Metric::EMax ? g4(v * 1e-6) + " MJ/m²" : g4(v * 1e-3) + " kN s/m²";
  };
  if (p.limits.empty()) {
    out << "no wall limit to predict from: a converged threshold series needs debris-only runs (wall_type none) "
           "of the two impacts that bracket it\n";
  }
  for (const auto& l : p.limits) {
    out << l.title << ": limit in debris-only " << (l.metric == db::Metric::EMax ? "Ê_max" : "Î_max") << " between "
        << load_text(l.metric, l.safe_load) << " (safe) and " << load_text(l.metric, l.fail_load) << " (fails)"
        << (l.separates() ? "" : " — does NOT separate: every prediction is \"run it\"") << ", from " << l.series.size()
        << " series\n";
  }
  int scored = 0, agree = 0, within = 0;
  if (!p.predictions.empty()) out << "\nthreat (V, m′, H_d) | wall | debris-only load | predicted | full run | agrees\n";
  for (const auto& x : p.predictions) {
    out << impact_text(x.impact) << " | " << x.limit->title << " | " << load_text(x.limit->metric, *x.load) << " | "
        << x.predicted << " | " << (x.actual ? *x.actual : "—") << " | "
        << (x.agrees ? (*x.agrees ? "yes" : "NO") : "—") << "\n";
    if (x.agrees) ++scored, agree += *x.agrees;
    if (x.predicted.rfind("within", 0) == 0) ++within;
  }
  for (const auto& m : p.missing)
    out << "missing: a debris-only run of " << impact_text(m.impact) << " (brackets " << m.series << ")\n";
  out << "\n" << p.predictions.size() << " predictions, " << within << " within the band (run them), " << scored
      << " with a full run to compare: " << agree << " agree\n";
}

int predict_command(const std::string& db_path, const std::string& study_name, std::ostream& out) {
  db::Store store = db::Store::open(db_path, db::OpenMode::ReadOnly);
  int shown = 0;
  for (const auto& st : store.studies()) {
    if (!study_name.empty() && st.name != study_name) continue;
    std::vector<db::SeriesRecord> series = store.series_of_study(st.id);
    std::vector<std::vector<db::RunRecord>> runs;
    for (const auto& s : series) runs.push_back(store.runs_of_series(s.id));
    if (shown++) out << "\n";
    out << "study " << st.name << "\n";
    print_predictions(out, predict(series, runs));
  }
  return shown == 0 && !study_name.empty() ? 2 : 0;
}

}  // namespace whipple::study
