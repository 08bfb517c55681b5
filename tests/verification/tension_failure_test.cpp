// A plate pulled apart in uniaxial strain (periodic in x, gripped top and
// bottom) must fail when the Johnson-Cook damage of eqs. (15)-(16) reaches 1,
// and a failed particle must carry no tension afterwards (docs/assumptions.md).
//
// Reference: the same homogeneous deformation integrated as an ODE here,
// independently of the SPH operators: ρ = ρ0 L0/L, ṡ_yy = 4/3 G ε̇, the
// deviator returned to the yield surface, de/dt = σ_yy ε̇/ρ, and damage from
// the plastic strain accrued under tension.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "solver/materials/eos.h"
#include "solver/materials/johnson_cook.h"
#include "support/blocks.h"
#include "support/paper_materials.h"

using namespace whipple;
using namespace whipple::solver;

namespace {

constexpr double kGripSpeed = 100.0;   // m/s, each grip
constexpr double kHalfLength = 1.0e-3; // the plate spans y ∈ [−1, 1] mm

// Time at which the homogeneous material point reaches D = 1.
double reference_failure_time(const Material& al) {
  const double L0 = 2 * kHalfLength, G = al.jc.shear_modulus;
  double t = 0, L = L0, e = 0, syy = 0, eps_p = 0, D = 0;
  const double dt = 1e-11;
  while (D < 1.0 && t < 1e-4) {
    const double rate = 2 * kGripSpeed / L;            // ε̇_yy
    const double rho = al.eos.rho0 * L0 / L;
    const double p = mie_gruneisen(al.eos, rho, e).pressure;
    const double T = al.jc.room_temperature + e / al.specific_heat;
    // In uniaxial strain s_xx = s_zz = −s_yy/2, so σ̄ = 3/2 |s_yy|, and the
    // effective deviatoric strain rate is 2/3 ε̇.
    const double eff_rate = 2.0 / 3.0 * rate;
    e += (syy - p) * rate / rho * dt;
    syy += 4.0 / 3.0 * G * rate * dt;
    const double sbar = 1.5 * std::abs(syy);
    const double yield = johnson_cook_yield(al.jc, eps_p, eff_rate, T);
    if (sbar > yield) {
      const double d_eps = (sbar - yield) / (3 * G);
      syy *= yield / sbar;
      eps_p += d_eps;
      const double p_now = mie_gruneisen(al.eos, rho, e).pressure;
      if (p_now < 0)
        D += d_eps / johnson_cook_fracture_strain(al.damage, al.jc, p_now, yield, eff_rate, T);
    }
    L += 2 * kGripSpeed * dt;
    t += dt;
  }
  return t;
}

}  // namespace

TEST(TensionFailure, PlateFailsWhereJohnsonCookSaysAndThenCarriesNoTension) {
  auto al = test_support::paper_aluminium();
  // Table 1's D1 = D2 = 0.13 need ~30% stretch in uniaxial strain, far into
  // the regime where SPH in tension clumps (the tensile instability, and the
  // numerical fracture the paper's particle generation is there to stop); the
  // plate would then fail early at its clumps, not where eq. (16) says. A
  // fracture strain ten times smaller keeps the triaxiality (D3) and rate (D4)
  // terms and fails the plate while it is still homogeneous.
  al.damage.D1 = 0.013;
  al.damage.D2 = 0.013;
  const double dx = 0.05e-3, width = 4 * dx, grip = 4 * dx;
  ScenarioSpec spec;
  spec.materials = {al};
  spec.spacing = dx;
  auto top = test_support::block("top grip", 0, width, kHalfLength, kHalfLength + grip, 0, kGripSpeed);
  auto bottom = test_support::block("bottom grip", 0, width, -kHalfLength - grip, -kHalfLength, 0, -kGripSpeed);
  top.driven = bottom.driven = true;
  spec.bodies = {test_support::block("plate", 0, width, -kHalfLength, kHalfLength), top, bottom};
  spec.bonded = {{"plate", "top grip"}, {"plate", "bottom grip"}};
  spec.settings.geometry = {true, 0.0, width};
  auto built = build_scenario(spec);
  // Start from the homogeneous velocity field of the stretch, v = ε̇ y, so no
  // wave is launched and the plate deforms uniformly.
  for (std::size_t i = 0; i < built.particles.size(); ++i)
    if (built.particles.body[i] == 0)
      built.particles.vy[i] = kGripSpeed * built.particles.y[i] / kHalfLength;
  Simulation sim(std::move(built.model), std::move(built.particles), spec.settings);

  const double t_ref = reference_failure_time(al);
  double t_first_failure = -1;
  while (sim.time() < 1.3 * t_ref) {
    sim.step();
    const auto& ps = sim.particles();
    for (std::size_t i = 0; i < ps.size() && t_first_failure < 0; ++i)
      if (ps.body[i] == 0 && ps.has(i, kFailed)) t_first_failure = sim.time();
    if (t_first_failure > 0) {
      // Every failed particle: no deviatoric stress and no tension.
      for (std::size_t i = 0; i < ps.size(); ++i) {
        if (!ps.has(i, kFailed)) continue;
        ASSERT_GE(ps.p[i], 0.0);
        ASSERT_EQ(ps.sxx[i], 0.0);
        ASSERT_EQ(ps.sxy[i], 0.0);
      }
    }
  }
  std::printf("failure: SPH %.4g s, homogeneous reference %.4g s\n", t_first_failure, t_ref);
  ASSERT_GT(t_first_failure, 0.0) << "the plate never failed";
  EXPECT_NEAR(t_first_failure, t_ref, 0.05 * t_ref);
}
