#pragma once
// When a run of the paper's configuration may end: as soon as its verdict can
// no longer change (docs/walls.md "End time").
//
// Every check_interval of simulated time the monitor measures
//   - the zone energy: the kinetic energy of the intact (not loose) wall
//     material inside the impact zone (|x − x_impact| ≤ zone_half_width, from
//     one wall thickness above the top face to one below the rear face),
//     relative to the whole wall's mean velocity, so the free wall's drift
//     does not count; its peak is kept;
//   - the damage: the loose wall particles (outcome.h step 1) and the damage
//     depth, the deepest initial depth of a loose particle within the zone
//     as a share of the wall thickness (a perforation needs it to reach 1);
//   - the pending debris energy: ½ m′|u|² of the non-wall particles above
//     the sensor line, inside its span, moving towards it fast enough to
//     cross it before the hard limit (what arrives later is never counted,
//     however long one waits).
// The run is "settled" once, after the first debris crossing, for a whole
// quiet_time: the pending energy has stayed below flux_fraction of the energy
// already crossed, the zone energy below settle_fraction of its peak, the
// damage depth has not grown and the loose count has not grown by more than
// failure_growth of itself, and the wall is not cracked through (no loose
// particle of the zone from the wall's rear row: a cut through the whole
// thickness opens into a hole or not by the motion of what it cut free,
// which the zone energy does not judge; settle_cracked_through lifts this).
// It is "perforated" once perforation_hold has passed
// since the outcome monitor first saw P (which it keeps once seen: a hole
// that a moving piece closes again stays P) and the pending energy is
// below flux_fraction too (the Ê profile of a perforated run is complete, so the threshold search
// compares like with like). Without a wall only the pending energy decides
// ("flux_passed"). The simulation's end time is the hard limit.
#include <memory>
#include <string>
#include <vector>

#include "solver/output/run_summary.h"
#include "solver/sensors/flux_sensor.h"
#include "solver/sensors/outcome.h"
#include "solver/sensors/wall_summary.h"
#include "solver/simulation.h"

namespace whipple::solver {

struct RunEndSettings {
  double check_interval = 0.5e-6;   // s of simulated time between measurements
  double zone_half_width = 50e-3;   // m about the shot line
  double settle_fraction = 0.5;     // zone energy below this × its peak
  double failure_growth = 0.05;     // loose count may grow by this share during the calm
  double quiet_time = 30e-6;        // s the calm must last (docs/walls.md "End time")
  double flux_fraction = 0.01;      // pending debris energy below this × energy crossed
  bool stop_on_perforation = true;
  double perforation_hold = 2e-6;   // s from the first P before the run stops
  // true: a wall cracked through to its rear row may settle too (the rule
  // before docs/walls.md "End time", "Cracked through").
  bool settle_cracked_through = false;
};

class RunEndMonitor final : public StepObserver, public output::SummaryContributor {
 public:
  // `outcome` may be null (no wall: debris only).
  RunEndMonitor(RunEndSettings settings, WallGeometry wall, FluxSensorSettings line,
                std::shared_ptr<const DebrisFluxSensor> sensor,
                std::shared_ptr<const OutcomeMonitor> outcome);

  void on_step(const Simulation& sim) override;
  std::string stop_reason() const override { return reason_; }
  std::string checkpoint_name() const override { return "run_end"; }
  const RunEndSettings& settings() const { return settings_; }
  void checkpoint(checkpoint::Archive& a) override;
  void write_json(output::JsonWriter& w) const override;

  struct Sample {
    double t = 0, zone_energy = 0, pending = 0;
    long loose = 0;
    double depth = 0;  // damage depth, share of the wall thickness
    // A loose zone particle began within one own spacing of the rear face.
    bool through = false;
  };
  // One measurement of the state, and the decision on it (on_step does
  // both every check_interval; public for tests).
  Sample measure(const Simulation& sim) const;
  void observe(const Sample& s);
  const std::vector<Sample>& history() const { return history_; }
  double peak_zone_energy() const { return peak_; }

 private:
  void decide(const Sample& s);

  RunEndSettings settings_;
  WallGeometry wall_;
  FluxSensorSettings line_;
  std::shared_ptr<const DebrisFluxSensor> sensor_;
  std::shared_ptr<const OutcomeMonitor> outcome_;
  std::vector<Sample> history_;
  double next_ = 0;
  double peak_ = 0, peak_time_ = 0;
  double calm_since_ = -1;
  long calm_loose_ = 0;
  double calm_depth_ = 0;
  std::string reason_;
};

}  // namespace whipple::solver
