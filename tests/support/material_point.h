#pragma once
// Test support: a single material point driven by a prescribed velocity
// gradient, for verifying a constitutive model without SPH. It runs the solver's own
// per-particle functions (update_eos, stress_rates,
// update_strength_and_failure) in the order Simulation::step does: classical
// RK4 over ρ, e and s with the EOS refreshed before every stage, then the EOS,
// strength and fracture updates after the step.
#include <cstdint>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "solver/materials/material.h"
#include "solver/model.h"
#include "solver/particles.h"
#include "solver/physics/constitutive.h"
#include "solver/physics/sph_forces.h"
#include "solver/rk4.h"

namespace whipple::test_support {

using namespace whipple::solver;

// L^{αβ} = ∂u^α/∂x^β in the x-y plane (plane strain: no z gradients).
struct VelocityGradient {
  double xx = 0, xy = 0, yx = 0, yy = 0;
};

class MaterialPoint {
 public:
  // At the material's reference density, zero internal energy and stress.
  // ply_angle_deg is the layer's angle (composites: 0° or 90°).
  explicit MaterialPoint(const Material& material, double ply_angle_deg = 0.0);

  // Advances by dt with L held constant over the step.
  void step(const VelocityGradient& L, double dt);

  double time() const { return time_; }
  // Accumulated strain ∫ D dt (D the symmetric part of L), global frame;
  // ε_zz = 0 by plane strain. xy is the tensor component.
  double strain_xx() const { return strain_[0]; }
  double strain_yy() const { return strain_[1]; }
  double strain_xy() const { return strain_[2]; }
  // Total stress σ = s − P δ, eq. (7).
  double sigma_xx() const { return ps_.sxx[0] - ps_.p[0]; }
  double sigma_yy() const { return ps_.syy[0] - ps_.p[0]; }
  double sigma_zz() const { return ps_.szz[0] - ps_.p[0]; }
  double sigma_xy() const { return ps_.sxy[0]; }
  double pressure() const { return ps_.p[0]; }
  double eps_p() const { return ps_.eps_p[0]; }
  std::int32_t flags() const { return ps_.flags[0]; }

  const ParticleSet& particles() const { return ps_; }
  const Model& model() const { return model_; }

 private:
  void stage_rates(double k[6]);

  Model model_;
  ParticleSet ps_;
  Derivatives grad_;
  StressRates rates_;
  double time_ = 0;
  double strain_[3] = {0, 0, 0};
};

inline MaterialPoint::MaterialPoint(const Material& material, double ply_angle_deg) {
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
inline void MaterialPoint::stage_rates(double k[6]) {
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

inline void MaterialPoint::step(const VelocityGradient& L, double dt) {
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
  using rk4::kStageOffset;
  using rk4::kWeight;
  for (int stage = 0; stage < 4; ++stage) {
    stage_rates(k);
    for (int f = 0; f < 6; ++f) {
      acc[f] += kWeight[stage] * dt * k[f];
      *state[f] = stage == 3 ? y0[f] + acc[f] : y0[f] + kStageOffset[stage + 1] * dt * k[f];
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

}  // namespace whipple::test_support
