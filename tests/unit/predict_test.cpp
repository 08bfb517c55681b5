// Predicting a verdict from a debris-only run (docs/studies.md "Predicting
// from debris-only runs"), on synthetic records: a wall that fails when the
// debris-only Ê_max of the impact exceeds 0.7 MJ/m², with Ê_max = 0.05 V²
// (V in km/s, MJ/m²) at m′ = 0.11 g/cm and Ê_max ∝ m′ at 4 km/s. A velocity
// series and a mass series on the wall give its band; every debris-only
// threat is then predicted, and scored where a full run exists.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "study/search/planner.h"
#include "study/search/predict.h"

using namespace whipple;
using namespace whipple::study;

namespace {

db::SeriesRecord series(const std::string& key, const std::string& wall, const std::string& variable) {
  db::SeriesRecord s;
  s.key = key;
  s.kind = wall == "none" ? "sweep" : "threshold";
  s.wall_type = wall;
  if (wall != "none") s.wall_thickness_m = 16e-3;
  s.projectile_mass_kg_per_m = 0.011;
  s.shield_thickness_m = 1.4e-3;
  s.velocity_m_per_s = 4000;
  if (variable == "velocity") s.velocity_m_per_s.reset();
  if (variable == "projectile_mass") s.projectile_mass_kg_per_m.reset();
  s.variable = variable;
  s.resolution = "coarse";
  s.inputs_json = "{\"scenario\": \"paper.yaml\", \"set\": [], \"search_method\": \"bisection\"}";
  return s;
}

db::RunRecord run(double value, const std::string& outcome, double e_max) {
  db::RunRecord r;
  r.value = value;
  r.state = "completed";
  r.outcome = outcome;
  r.e_max = e_max;
  return r;
}

// The synthetic debris-only load of an impact (J/m²).
double load(double v_m_s, double m_kg_m) { return 0.05e6 * (v_m_s / 1e3) * (v_m_s / 1e3) * (m_kg_m / 0.011); }
std::string verdict(double v, double m) { return load(v, m) > 0.7e6 ? "P" : "NP"; }

}  // namespace

TEST(Predict, DebrisOnlyLoadsAgainstTheWallsBandPredictTheVerdicts) {
  std::vector<db::SeriesRecord> ss;
  std::vector<std::vector<db::RunRecord>> rs;
  // The wall, searched in velocity at 0.11 g/cm (limit sqrt(14) = 3.74 km/s):
  // bracket 3.5 (NP) .. 3.75 (P).
  ss.push_back(series("v", "1", "velocity"));
  rs.push_back({});
  for (double v : {3000.0, 4000.0, 3500.0, 3750.0}) rs.back().push_back(run(v, verdict(v, 0.011), 0));
  // ... and in mass at 4 km/s (limit 0.0096 kg/m): bracket 0.009 (NP) .. 0.01 (P).
  ss.push_back(series("m", "1", "projectile_mass"));
  rs.push_back({});
  for (double m : {0.006, 0.011, 0.009, 0.01}) rs.back().push_back(run(m, verdict(4000, m), 0));
  // Debris-only threats: velocities at 0.11 g/cm (the bracket's among them).
  ss.push_back(series("dv", "none", "velocity"));
  rs.push_back({});
  for (double v : {3000.0, 3500.0, 3750.0, 4000.0, 4500.0}) rs.back().push_back(run(v, "", load(v, 0.011)));
  // ... and masses at 4 km/s, the mass bracket's among them.
  ss.push_back(series("dm", "none", "projectile_mass"));
  rs.push_back({});
  for (double m : {0.005, 0.009, 0.01, 0.0095}) rs.back().push_back(run(m, "", load(4000, m)));

  const PredictionSet p = predict(ss, rs);
  ASSERT_EQ(p.limits.size(), 1u);
  const WallLimit& l = p.limits[0];
  // The band: largest safe debris load over both series, smallest failing one.
  // Velocity: safe 3.5 km/s -> 0.6125, fails 3.75 -> 0.703; mass: safe 0.009 ->
  // 0.6545, fails 0.01 -> 0.727 MJ/m². So 0.6545 .. 0.703.
  EXPECT_EQ(l.metric, db::Metric::EMax);
  EXPECT_NEAR(l.safe_load, load(4000, 0.009), 1e-6);
  EXPECT_NEAR(l.fail_load, load(3750, 0.011), 1e-6);
  EXPECT_TRUE(l.separates());
  EXPECT_TRUE(p.missing.empty());
  ASSERT_EQ(p.predictions.size(), 9u);
  int agree = 0, scored = 0, within = 0;
  for (const auto& x : p.predictions) {
    const double v = x.impact.velocity.value(), m = x.impact.projectile_mass.value();
    SCOPED_TRACE(impact_text(x.impact));
    if (load(v, m) >= l.fail_load) EXPECT_EQ(x.predicted, "P");
    else if (load(v, m) <= l.safe_load) EXPECT_EQ(x.predicted, "not P");
    else EXPECT_EQ(x.predicted, "within the band: run it");
    if (x.predicted.rfind("within", 0) == 0) ++within;
    if (x.agrees) ++scored, agree += *x.agrees;
  }
  // 0.0095 kg/m at 4 km/s: 0.691 MJ/m², inside the band.
  EXPECT_EQ(within, 1);
  // The full runs at the threats' impacts: 3, 3.5, 3.75, 4 km/s and 0.009, 0.01 kg/m; all agree.
  EXPECT_EQ(scored, 6);
  EXPECT_EQ(agree, 6);
  std::ostringstream o;
  print_predictions(o, p);
  EXPECT_NE(o.str().find("9 predictions, 1 within the band (run them), 6 with a full run to compare: 6 agree"),
            std::string::npos) << o.str();
}

// Without a debris-only run of a bracketing impact the wall has no band,
// and the impact that is missing is named.
TEST(Predict, AMissingDebrisOnlyRunIsNamed) {
  std::vector<db::SeriesRecord> ss{series("v", "1", "velocity"), series("dv", "none", "velocity")};
  std::vector<std::vector<db::RunRecord>> rs{{run(3500, "NP", 0), run(3750, "P", 0)},
                                             {run(3500, "", load(3500, 0.011))}};
  const PredictionSet p = predict(ss, rs);
  ASSERT_EQ(p.missing.size(), 1u);
  EXPECT_NEAR(*p.missing[0].impact.velocity, 3750, 1e-9);
  EXPECT_TRUE(p.limits.empty());
}

// The guided start's prediction (planner.h: predicted_limit): references on
// the wall at other impacts, carried by Ê ∝ V² m′ / H_d (Î ∝ V m′ / H_d),
// give the series' limit exactly when the loads follow that law.
TEST(Predict, PredictedLimitCarriesReferenceLoadsByTheDebrisScaling) {
  const double k = 0.71e6 * 1.4e-3 / (3500.0 * 3500.0 * 0.011);  // Ê_max,b = 0.71 MJ/m² at 3.5 km/s
  auto e_law = [&](double v, double m, double hd) { return k * v * v * m / hd; };
  std::vector<ReferenceRun> refs;
  for (double v : {3000.0, 3500.0, 4000.0})
    refs.push_back({Impact{v, 0.011, 1.4e-3}, e_law(v, 0.011, 1.4e-3), std::nullopt});
  refs.push_back({Impact{4000.0, 0.02, 2.0e-3}, e_law(4000, 0.02, 2.0e-3), std::nullopt});
  const LoadGuide guide{db::Metric::EMax, 0.71e6, std::nullopt};
  // Mass at 4 km/s, 1.4 mm: 0.011 (3.5/4)² kg/m.
  auto mass = series("m", "1", "projectile_mass");
  const auto m = predicted_limit(mass, guide, refs);
  ASSERT_TRUE(m);
  EXPECT_NEAR(*m, 0.011 * (3.5 / 4) * (3.5 / 4), 1e-12);
  // Velocity at 0.011 kg/m and a 2.8 mm shield: 3.5 km/s × sqrt(2).
  auto vel = series("v", "1", "velocity");
  vel.shield_thickness_m = 2.8e-3;
  const auto v = predicted_limit(vel, guide, refs);
  ASSERT_TRUE(v);
  EXPECT_NEAR(*v, 3500.0 * std::sqrt(2.0), 1e-6);
  // Shield thickness at 4 km/s, 0.011 kg/m: 1.4 mm (4/3.5)².
  auto hd = series("h", "1", "shield_thickness");
  hd.shield_thickness_m.reset();
  const auto h = predicted_limit(hd, guide, refs);
  ASSERT_TRUE(h);
  EXPECT_NEAR(*h, 1.4e-3 * (4 / 3.5) * (4 / 3.5), 1e-15);
  // Î ∝ V m′ / H_d: 500 N s/m² at 3.5 km/s gives the mass limit 0.011 × 3.5/4.
  std::vector<ReferenceRun> irefs = {{Impact{3500.0, 0.011, 1.4e-3}, std::nullopt, 500.0}};
  const auto mi = predicted_limit(mass, LoadGuide{db::Metric::IMax, 500.0, std::nullopt}, irefs);
  ASSERT_TRUE(mi);
  EXPECT_NEAR(*mi, 0.011 * 3.5 / 4, 1e-12);
  // An impact component the series does not fix: no prediction.
  auto open_shield = series("v2", "1", "velocity");
  open_shield.shield_thickness_m.reset();
  EXPECT_FALSE(predicted_limit(open_shield, guide, refs));
}
