#pragma once
// The time step of eq. (23) over a run, and the particle that set it, for
// result.json "time_step_history": where a run spends its steps, and what
// to look at when the step collapses (docs/walls.md "End time").
#include <cstdint>
#include <string>
#include <vector>

#include "solver/output/run_summary.h"
#include "solver/simulation.h"

namespace whipple::solver {

class TimeStepHistory final : public StepObserver, public output::SummaryContributor {
 public:
  // A sample every `interval` s of simulated time (> 0), and at once after
  // any step shorter than kCollapseFactor × the last sample's.
  static constexpr double kCollapseFactor = 0.25;
  explicit TimeStepHistory(double interval);

  void on_start(const Simulation& sim) override { sample(sim); }
  void on_step(const Simulation& sim) override;
  void on_end(const Simulation& sim) override { sample(sim); }
  void write_json(output::JsonWriter& w) const override;
  std::string checkpoint_name() const override { return "time_step_history"; }
  void checkpoint(checkpoint::Archive& a) override;

  struct Sample {
    double t = 0, dt = 0;      // s; dt: eq. (23) for the state at t
    long step = 0;
    std::int64_t id = -1;      // the limiting particle
    std::string body, material;
    double h = 0, signal_speed = 0, speed = 0, rho = 0, pressure = 0;
    std::uint32_t flags = 0;
  };
  const std::vector<Sample>& samples() const { return samples_; }

 private:
  void sample(const Simulation& sim);
  double interval_;
  double next_ = 0;
  std::vector<Sample> samples_;
};

}  // namespace whipple::solver
