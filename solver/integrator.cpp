// Classical fourth-order Runge-Kutta over the state container (section 2.5,
// step 1): the fields of WHIPPLE_STATE_FIELDS and, for each, the array of
// its stage rate. The integrator only combines them; the rates come from
// the packages (solver/packages/package.h).
#include <chrono>

#include "solver/rk4.h"
#include "solver/simulation.h"

namespace whipple::solver {

void Simulation::rk4_step(double dt) {
  const std::size_t n = ps_.size();
  double* field[kStateFieldCount];
  double* start[kStateFieldCount];
  double* sum[kStateFieldCount];
  for (int f = 0; f < kStateFieldCount; ++f) {
    y0_[f].resize(n);
    acc_[f].resize(n);
    field[f] = ps_.state_field(f)->data();
    start[f] = y0_[f].data();
    sum[f] = acc_[f].data();
  }
  // Y0 and the zeroed sum in one parallel pass: serial copies of ten fields
  // would leave the second thread waiting every step.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    for (int f = 0; f < kStateFieldCount; ++f) {
      start[f][i] = field[f][i];
      sum[f][i] = 0.0;
    }

  using rk4::kStageOffset;
  using rk4::kWeight;
  double integrate_seconds = 0;

  for (int stage = 0; stage < 4; ++stage) {
    evaluate_stage_rates();  // K_stage at the current stage state, from every package
    const auto t0 = std::chrono::steady_clock::now();
    const double w = kWeight[stage] * dt;
    const bool last = stage == 3;
    const double next = last ? 0.0 : kStageOffset[stage + 1] * dt;
    double* state[kStateFieldCount];
    const double* k[kStateFieldCount];
    for (int f = 0; f < kStateFieldCount; ++f) state[f] = ps_.state_field(f)->data();
    stage_rate_fields(k);

#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      // The ten rates read first: dx/dt is the velocity this loop updates,
      // and this form keeps the compiler's contraction of the sums the same
      // as before the packages (results identical to the last digit).
      double ki[kStateFieldCount];
      for (int f = 0; f < kStateFieldCount; ++f) ki[f] = k[f][i];
      for (int f = 0; f < kStateFieldCount; ++f) {
        acc_[f][i] += w * ki[f];
        state[f][i] = last ? y0_[f][i] + acc_[f][i] : y0_[f][i] + next * ki[f];
      }
    }
    integrate_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (auto& p : packages_) p->stage_combined(*this, kWeight[stage]);
  }
  timings_.integrate += integrate_seconds;
}

void Simulation::stage_rate_fields(const double* k[kStateFieldCount]) const {
  // The rate of each state field, in the order of WHIPPLE_STATE_FIELDS:
  // dx/dt = u (the stage state's own velocity), du/dt, dρ/dt, de/dt, ds/dt.
  const double* rates[kStateFieldCount] = {ps_.vx.data(),      ps_.vy.data(),      rates_.dvx.data(),
                                           rates_.dvy.data(),  rates_.drho.data(), rates_.de.data(),
                                           srates_.sxx.data(), srates_.syy.data(), srates_.sxy.data(),
                                           srates_.szz.data()};
  for (int f = 0; f < kStateFieldCount; ++f) k[f] = rates[f];
}

}  // namespace whipple::solver
