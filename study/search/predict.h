#pragma once
// Answers without new wall runs (docs/studies.md "Predicting from debris-only
// runs"): the paper's finding is that a wall fails at a load of its own,
// Ê_max,b, whatever the impact that brings it. So once a wall's limit is
// known, a threat's debris-only run (no wall: about a fifth of the cost)
// predicts the threat's verdict on that wall.
//
// The wall's limit is taken in the same terms as the threat's load: the
// debris-only loads of the two impacts that bracket each of its threshold
// series (its largest safe and its smallest failing impact). Debris-only
// loads are not the loads measured with the wall (the wall's own reaction
// changes what crosses the sensor line), so like is compared with like.
// Over every series of the wall, the limit is the band between the largest
// safe load and the smallest failing load; a threat's debris-only load above
// the band predicts P, below it not P, inside it "within the band: run it"
// (a load equal to an edge takes that edge's verdict). Where the store also holds a full run of the threat on the wall, the
// prediction is scored against it.
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "db/limits.h"
#include "db/store.h"

namespace whipple::study {

// An impact: the threat's velocity, projectile mass per length and shield thickness (SI).
struct Impact {
  std::optional<double> velocity, projectile_mass, shield_thickness;
};
// The impact of a series' run at `value` (its searched variable at the value, the rest fixed).
Impact impact_of(const db::SeriesRecord& s, double value);
// Equal within 0.1 % in each of the three (a missing one matches only a missing one).
bool same_impact(const Impact& a, const Impact& b);
std::string impact_text(const Impact& i);  // "4 km/s, 0.11 g/cm, 1.4 mm"

// A wall's limit as a band of debris-only load.
struct WallLimit {
  std::string wall;           // the wall's identity (planner's wall_identity)
  std::string title;          // in words: "wall 1, 16 mm, default"
  db::Metric metric = db::Metric::EMax;
  double safe_load = 0;       // the largest debris-only load of a safe bracketing impact
  double fail_load = 0;       // the smallest of a failing one
  std::vector<std::string> series;  // the series it comes from
  bool separates() const { return safe_load < fail_load; }
};

struct Prediction {
  Impact impact;
  std::optional<double> load;      // the threat's debris-only load in the limit's metric
  const WallLimit* limit = nullptr;
  std::string predicted;           // "P", "not P", "within the band: run it"
  std::optional<std::string> actual;  // the outcome of a full run of the threat on the wall
  std::optional<bool> agrees;      // where both are known and the prediction is not "run it"
};

// What is missing for a wall's limit (a debris-only run of a bracketing impact).
struct MissingLoad {
  std::string wall_title, series;
  Impact impact;
};

struct PredictionSet {
  std::vector<WallLimit> limits;
  std::vector<Prediction> predictions;
  std::vector<MissingLoad> missing;
};

// From the series of one study and their completed runs (same order). The
// metric of a wall is Ê_max where its band separates, else Î_max where that
// separates, else Ê_max (reported as not separating: every threat is "run it").
PredictionSet predict(const std::vector<db::SeriesRecord>& series, const std::vector<std::vector<db::RunRecord>>& runs);

void print_predictions(std::ostream& out, const PredictionSet& p);

// `whipple predict [--db FILE] [--study NAME]`.
int predict_command(const std::string& db, const std::string& study, std::ostream& out);

}  // namespace whipple::study
