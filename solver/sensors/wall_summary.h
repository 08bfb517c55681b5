#pragma once
// What the rear wall felt, for result.json (docs/design.md "result.json"):
//   - FluxSummary writes e_max_J_per_m2, e_max_x_m, fluence_profile and
//     flux_history from a DebrisFluxSensor;
//   - OutcomeMonitor classifies the wall (solver/sensors/outcome.h) every
//     check_interval of simulated time once the wall is awake, and at the end;
//     it keeps the most severe class seen (P > SP > NP: material that has
//     left through a hole has left, even if it later flies out of the domain
//     box) and writes "outcome" and "outcome_details".
#include <memory>

#include "solver/output/run_summary.h"
#include "solver/sensors/flux_sensor.h"
#include "solver/sensors/outcome.h"
#include "solver/simulation.h"

namespace whipple::solver {

class FluxSummary final : public output::SummaryContributor {
 public:
  explicit FluxSummary(std::shared_ptr<const DebrisFluxSensor> sensor) : sensor_(std::move(sensor)) {}
  void write_json(output::JsonWriter& w) const override;

 private:
  std::shared_ptr<const DebrisFluxSensor> sensor_;
};

class OutcomeMonitor final : public StepObserver, public output::SummaryContributor {
 public:
  // `check_interval` in seconds of simulated time (> 0).
  OutcomeMonitor(WallGeometry wall, OutcomeSettings settings, double check_interval);

  void on_step(const Simulation& sim) override;
  void on_end(const Simulation& sim) override;
  void write_json(output::JsonWriter& w) const override;
  std::string checkpoint_name() const override { return "outcome_monitor"; }
  void checkpoint(checkpoint::Archive& a) override;

  // Classifies now (also usable without a run).
  void check(const Simulation& sim);
  bool checked() const { return checks_ > 0; }
  Outcome outcome() const { return worst_.outcome; }
  const OutcomeReport& worst() const { return worst_; }
  const OutcomeReport& last() const { return last_; }
  double outcome_time() const { return worst_time_; }  // s; when the worst class was first seen

 private:
  WallGeometry wall_;
  OutcomeSettings settings_;
  double interval_;
  double next_ = 0;
  int checks_ = 0;
  OutcomeReport worst_, last_;
  double worst_time_ = 0, last_time_ = 0;
};

}  // namespace whipple::solver
