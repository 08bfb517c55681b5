#include "solver/materials/material_point.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace whipple::solver {

MaterialPoint::MaterialPoint(const Material& material, double ply_angle_deg) {
  model_.materials = {material};
  model_.bodies = {{"point", BodyRole::Other, false}};
  model_.layers = {{"point", 0, 0, ply_angle_deg}};
  model_.interactions.resize(1);
  ps_.resize(1);
  ps_.rho[0] = material.eos.rho0;
  ps_.mass[0] = material.eos.rho0;  // a unit cell of 1 m²; nothing depends on it
  ps_.h[0] = 1.0;
  ps_.temperature[0] = material.jc.room_temperature;
  grad_.resize(1);
  rates_.resize(1);
  update_eos(ps_, model_);
}

// State order: ρ, e, s_xx, s_yy, s_xy, s_zz.
void MaterialPoint::stage_rates(double k[6]) {
  update_eos(ps_, model_);
  const double Lxx = grad_.Lxx[0], Lyy = grad_.Lyy[0];
  grad_.drho[0] = -ps_.rho[0] * (Lxx + Lyy);  // continuity, which the lamina's stress rate reads
  stress_rates(ps_, model_, grad_, rates_);
  const double Dxy = 0.5 * (grad_.Lxy[0] + grad_.Lyx[0]);
  const double rho = ps_.rho[0], p = ps_.p[0];
  k[0] = grad_.drho[0];
  // ė = σ : D / ρ with σ = s − P δ (ε̇_zz = 0, so σ_zz does no work).
  k[1] = ((ps_.sxx[0] - p) * Lxx + (ps_.syy[0] - p) * Lyy + 2.0 * ps_.sxy[0] * Dxy) / rho;
  k[2] = rates_.sxx[0]; k[3] = rates_.syy[0]; k[4] = rates_.sxy[0]; k[5] = rates_.szz[0];
}

void MaterialPoint::step(const VelocityGradient& L, double dt) {
#ifdef _OPENMP
  // One particle: the solver's parallel loops would spend the step waking
  // threads. Run them on this thread only, and restore the setting after.
  struct SingleThread {
    int saved = omp_get_max_threads();
    SingleThread() { omp_set_num_threads(1); }
    ~SingleThread() { omp_set_num_threads(saved); }
  } single_thread;
#endif
  grad_.Lxx[0] = L.xx; grad_.Lxy[0] = L.xy; grad_.Lyx[0] = L.yx; grad_.Lyy[0] = L.yy;
  double* state[6] = {&ps_.rho[0], &ps_.e[0], &ps_.sxx[0], &ps_.syy[0], &ps_.sxy[0], &ps_.szz[0]};
  double y0[6], acc[6] = {0, 0, 0, 0, 0, 0}, k[6];
  for (int f = 0; f < 6; ++f) y0[f] = *state[f];
  static constexpr double kOffset[4] = {0.0, 0.5, 0.5, 1.0};
  static constexpr double kWeight[4] = {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0};
  for (int stage = 0; stage < 4; ++stage) {
    stage_rates(k);
    for (int f = 0; f < 6; ++f) {
      acc[f] += kWeight[stage] * dt * k[f];
      *state[f] = stage == 3 ? y0[f] + acc[f] : y0[f] + kOffset[stage + 1] * dt * k[f];
    }
  }
  // L is constant over the step, so its step average is L itself.
  update_eos(ps_, model_);
  update_strength_and_failure(ps_, model_, grad_);
  strain_[0] += L.xx * dt;
  strain_[1] += L.yy * dt;
  strain_[2] += 0.5 * (L.xy + L.yx) * dt;
  time_ += dt;
}

}  // namespace whipple::solver
