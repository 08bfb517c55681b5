// Classical fourth-order Runge-Kutta over ρ, u, e, s and x (section 2.5,
// step 1). The integrator only combines stage rates; the physics lives in
// Simulation::evaluate_rates().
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
  step_average_.resize(n);

  using rk4::kStageOffset;
  using rk4::kWeight;
  double integrate_seconds = 0;

  for (int stage = 0; stage < 4; ++stage) {
    evaluate_stage_rates();  // K_stage at the current stage state
    const auto t0 = std::chrono::steady_clock::now();
    const double w = kWeight[stage] * dt;
    const bool last = stage == 3;
    const double next = last ? 0.0 : kStageOffset[stage + 1] * dt;
    double* state[kStateFieldCount];
    for (int f = 0; f < kStateFieldCount; ++f) state[f] = ps_.state_field(f)->data();

#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const bool driven = ps_.flags[i] & kDriven;
      const double k[kStateFieldCount] = {
          state[2][i], state[3][i],                         // dx/dt = u
          driven ? 0.0 : rates_.dvx[i], driven ? 0.0 : rates_.dvy[i],
          rates_.drho[i], rates_.de[i],
          srates_.sxx[i], srates_.syy[i], srates_.sxy[i], srates_.szz[i]};
      for (int f = 0; f < kStateFieldCount; ++f) {
        acc_[f][i] += w * k[f];
        state[f][i] = last ? y0_[f][i] + acc_[f][i] : y0_[f][i] + next * k[f];
      }
      const double wl = kWeight[stage];
      step_average_.Lxx[i] += wl * rates_.Lxx[i];
      step_average_.Lxy[i] += wl * rates_.Lxy[i];
      step_average_.Lyx[i] += wl * rates_.Lyx[i];
      step_average_.Lyy[i] += wl * rates_.Lyy[i];
    }
    integrate_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  timings_.integrate += integrate_seconds;
}

}  // namespace whipple::solver
