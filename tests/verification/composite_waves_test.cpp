// Longitudinal elastic waves in a Gr/Ep ply, through the whole SPH solver:
// the orthotropic stiffness of Table 2 split between the Mie-Grüneisen EOS and
// the stored stress (docs/materials.md) must give the plane-strain wave speeds
// along and across the fibres within 3%.
//   Across the fibres (y), uniaxial strain: c = sqrt(C22/ρ0) = 2696 m/s, for a
//   0° ply (2 = y) and a 90° ply (3 = y, C33 = C22).
//   Along the fibres (x) of a 0° ply, uniaxial strain (on the axis of a thick
//   bar, before the release from its free faces arrives): c = sqrt(C11/ρ0)
//   = 9388 m/s. (A thin bar would give sqrt((C11 − C12²/C22)/ρ0) = 9341 m/s,
//   but its free surfaces, a few particles apart, are what SPH renders worst.)
// Each test is a Riemann problem: part of the ply starts moving at v0 towards
// the rest, and the compression front carries the particle velocity v0/2.
// The front's speed is the gauge distance over the difference of the times at
// which two gauge rows reach v0/4, which cancels the start-up of the front.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "solver/materials/composite.h"
#include "support/blocks.h"

using namespace whipple;
using namespace whipple::solver;
namespace cm = whipple::solver::composite;

namespace {

Material grep() {
  Material m;
  m.name = "grep";
  m.specific_heat = 1000.0;
  m.eos = {1600.0, 4690.0, 1.57, 0.87};  // ρ0, c0, ξ, Γ (Table 2)
  m.strength = StrengthModel::Orthotropic;
  CompositeParams& c = m.composite;
  c.E11 = 139e9; c.E22 = 9.85e9; c.G12 = 5.25e9; c.G23 = 3.8e9; c.nu12 = 0.25; c.nu23 = 0.38;
  c.a66 = 1.4;
  c.master_A = 8.96e-26; c.master_N = 2.7; c.master_rate_M = 0.08; c.master_reference_rate = 1e-3;
  c.Xt = c.Xc = 1.45e9; c.Yt = 0.26e9; c.Yc = 1.03e9; c.S12 = c.S23 = 0.465e9;
  return m;
}

// Time at which the mean of `velocity` over the particles within half a
// spacing of the gauge line first reaches `threshold` (linear in time between
// steps). `coord` picks the coordinate the gauge line is normal to.
struct Gauge {
  double position;
  double time = NAN;
  double last_value = 0, last_time = 0;
};

void advance_until_gauges_fire(Simulation& sim, double dx, Gauge* gauges, int n,
                               const std::function<double(const ParticleSet&, std::size_t)>& coord,
                               const std::function<double(const ParticleSet&, std::size_t)>& velocity,
                               double threshold, double t_max) {
  while (sim.time() < t_max) {
    sim.step();
    const ParticleSet& ps = sim.particles();
    bool all = true;
    for (int g = 0; g < n; ++g) {
      Gauge& G = gauges[g];
      if (!std::isnan(G.time)) continue;
      double sum = 0; int count = 0;
      for (std::size_t i = 0; i < ps.size(); ++i)
        if (std::abs(coord(ps, i) - G.position) < 0.5 * dx) { sum += velocity(ps, i); ++count; }
      const double v = sum / count;
      if (v >= threshold)
        G.time = G.last_time + (sim.time() - G.last_time) * (threshold - G.last_value) / (v - G.last_value);
      G.last_value = v; G.last_time = sim.time();
      all = all && !std::isnan(G.time);
    }
    if (all) return;
  }
}

// A plate periodic in x, `ply_angle` ply; its top part moves down at v0.
double speed_across(double ply_angle) {
  const double dx = 0.1e-3, width = 6 * dx, H = 170 * dx, v0 = 2.0;
  ScenarioSpec spec;
  spec.materials = {grep()};
  spec.spacing = dx;
  BodySpec plate = test_support::block("plate", 0, width, 0, H);
  plate.layers = {{"ply", 0, H, ply_angle}};
  spec.bodies = {plate};
  spec.settings.geometry = {true, 0.0, width};
  spec.settings.courant = 0.3;
  auto built = build_scenario(spec);
  const double split = 140 * dx;  // the front runs down from y = split
  for (std::size_t i = 0; i < built.particles.size(); ++i)
    if (built.particles.y[i] > split) built.particles.vy[i] = -v0;
  Simulation sim(std::move(built.model), std::move(built.particles), spec.settings);
  Gauge g[2] = {{split - 20.5 * dx}, {split - 120.5 * dx}};  // on particle rows
  const double c_est = 2700.0;
  advance_until_gauges_fire(
      sim, dx, g, 2, [](const ParticleSet& ps, std::size_t i) { return ps.y[i]; },
      [](const ParticleSet& ps, std::size_t i) { return -ps.vy[i]; }, 0.25 * v0,
      2.0 * 130 * dx / c_est);
  EXPECT_FALSE(std::isnan(g[0].time) || std::isnan(g[1].time)) << "front did not reach the gauges";
  return (g[0].position - g[1].position) / (g[1].time - g[0].time);
}

}  // namespace

TEST(CompositeWaves, LongitudinalSpeedAcrossTheFibresOfZeroDegreePly) {
  const cm::LaminaStiffness c = cm::lamina_stiffness(grep().composite);
  const double expect = std::sqrt(c.C22 / 1600.0);  // 2696 m/s
  const double measured = speed_across(0.0);
  std::printf("0 deg ply across the fibres: %.1f m/s (theory %.1f)\n", measured, expect);
  EXPECT_NEAR(measured, expect, 0.03 * expect) << "uniaxial strain across the fibres (2 = y)";
}

TEST(CompositeWaves, LongitudinalSpeedAcrossTheFibresOfNinetyDegreePly) {
  const cm::LaminaStiffness c = cm::lamina_stiffness(grep().composite);
  const double expect = std::sqrt(c.C22 / 1600.0);  // C33 = C22 by transverse isotropy
  const double measured = speed_across(90.0);
  std::printf("90 deg ply across the fibres: %.1f m/s (theory %.1f)\n", measured, expect);
  EXPECT_NEAR(measured, expect, 0.03 * expect) << "uniaxial strain across the fibres (3 = y)";
}

TEST(CompositeWaves, LongitudinalSpeedAlongTheFibresOfZeroDegreePly) {
  // A thick 0° bar along x, free everywhere: its left half moves right at v0
  // into the right half. On the bar's axis the front runs in uniaxial strain
  // (ε_yy = ε_zz = 0) until the release from the free faces at y = 0 and
  // y = T arrives; that release travels at most at the transverse speed
  // (2.7 km/s, 0.29 of the fibre speed), so it reaches ≤ 0.29 × 70 Δx = 20 Δx
  // into the bar by the time the front passes the far gauge: the axial band
  // |y − T/2| < 8 Δx of a bar 56 Δx thick is still in uniaxial strain.
  const double dx = 0.1e-3, L = 160 * dx, T = 56 * dx, v0 = 2.0;
  ScenarioSpec spec;
  spec.materials = {grep()};
  spec.spacing = dx;
  BodySpec bar = test_support::block("bar", 0, L, 0, T);
  bar.layers = {{"ply", 0, T, 0.0}};
  spec.bodies = {bar};
  spec.settings.courant = 0.3;
  auto built = build_scenario(spec);
  const double split = 0.5 * L;
  for (std::size_t i = 0; i < built.particles.size(); ++i)
    if (built.particles.x[i] < split) built.particles.vx[i] = v0;
  Simulation sim(std::move(built.model), std::move(built.particles), spec.settings);
  Gauge g[2] = {{split + 10.5 * dx}, {split + 70.5 * dx}};
  const cm::LaminaStiffness c = cm::lamina_stiffness(grep().composite);
  const double expect = std::sqrt(c.C11 / 1600.0);  // 9388 m/s
  const double mid = 0.5 * T, band = 8 * dx;
  advance_until_gauges_fire(
      sim, dx, g, 2,
      [=](const ParticleSet& ps, std::size_t i) {
        return std::abs(ps.y[i] - mid) < band ? ps.x[i] : -1.0;  // off-axis particles never match
      },
      [](const ParticleSet& ps, std::size_t i) { return ps.vx[i]; }, 0.25 * v0,
      2.0 * 80 * dx / expect);
  ASSERT_FALSE(std::isnan(g[0].time) || std::isnan(g[1].time)) << "front did not reach the gauges";
  const double measured = (g[1].position - g[0].position) / (g[1].time - g[0].time);
  std::printf("0 deg ply along the fibres: %.1f m/s (theory %.1f)\n", measured, expect);
  EXPECT_NEAR(measured, expect, 0.03 * expect) << "uniaxial-strain speed along the fibres";
  // The ply is 3.5 times faster along its fibres than across them (sqrt(C11/C22)).
  EXPECT_NEAR(measured / std::sqrt(c.C22 / 1600.0), std::sqrt(c.C11 / c.C22), 0.1);
}

// Two 0° plies of one wall meet through the contact interface of Figure 2:
// the upper ply (moving down at v0) strikes the lower one (at rest). Equal
// impedances: the interface carries σ_yy = −ρ0 c v0/2 (c = sqrt(C22/ρ0)) while
// they touch; the reflections from the free faces meet at the interface as
// tension after 2H/c, which the interface cannot carry, so the plies part
// with their velocities exchanged (upper at rest, lower at v0) and no stress
// left in either. The interface rows sum the other ply into their density
// (eq. 1) but not into their velocity gradient; the stored stress must take
// its bulk part from the same density rate as the EOS, or that difference,
// times ρ0 c0² (three times C22), is left behind as a spurious mean stress.
TEST(CompositeWaves, PliesInContactExchangeMomentumAndKeepNoStress) {
  const double dx = 0.1e-3, width = 6 * dx, H = 60 * dx, v0 = 2.0;
  ScenarioSpec spec;
  spec.materials = {grep()};
  spec.spacing = dx;
  BodySpec plate = test_support::block("plate", 0, width, 0, 2 * H);
  plate.layers = {{"upper", 0, H, 0.0}, {"lower", 0, H, 0.0}};  // not bonded: contact
  spec.bodies = {plate};
  spec.settings.geometry = {true, 0.0, width};
  spec.settings.courant = 0.3;
  auto built = build_scenario(spec);
  for (std::size_t i = 0; i < built.particles.size(); ++i)
    if (built.particles.y[i] > H) built.particles.vy[i] = -v0;
  Simulation sim(std::move(built.model), std::move(built.particles), spec.settings);
  const cm::LaminaStiffness c = cm::lamina_stiffness(grep().composite);
  const double rho0 = 1600.0, cL = std::sqrt(c.C22 / rho0);
  const double sigma_contact = rho0 * cL * 0.5 * v0;  // 4.31 MPa

  auto mean = [&](auto f, double ylo, double yhi) {
    const ParticleSet& ps = sim.particles();
    return test_support::mean_over(ps, [&](std::size_t i) { return f(ps, i); },
                                   [&](std::size_t i) { return ps.y[i] > ylo && ps.y[i] < yhi; });
  };
  auto syy = [](const ParticleSet& ps, std::size_t i) { return ps.syy[i] - ps.p[i]; };
  auto mean_stress = [](const ParticleSet& ps, std::size_t i) {
    return (ps.sxx[i] + ps.syy[i] + ps.szz[i]) / 3.0 - ps.p[i];
  };

  // While in contact (front 30 Δx deep): the band 5-20 Δx below the interface.
  while (sim.time() < 0.5 * H / cL) sim.step();
  const double s_contact = mean(syy, H - 20 * dx, H - 5 * dx);
  std::printf("interface stress %.3f MPa (1D impedance %.3f)\n", -s_contact / 1e6, sigma_contact / 1e6);
  EXPECT_NEAR(-s_contact, sigma_contact, 0.05 * sigma_contact);

  // Well after the parting (2H/c): velocities exchanged, no stress left.
  while (sim.time() < 3.0 * H / cL) sim.step();
  // By layer (the upper ply is the body's first layer), not by position.
  const ParticleSet& ps = sim.particles();
  auto layer_mean = [&](int layer) {
    return test_support::mean_over(ps, [&](std::size_t i) { return ps.vy[i]; },
                                   [&](std::size_t i) { return ps.layer[i] == layer; });
  };
  const double v_upper = layer_mean(0), v_lower = layer_mean(1);
  std::printf("after parting: upper %.3f m/s, lower %.3f m/s (v0 %.1f)\n", v_upper, v_lower, v0);
  // 10 %: the SPH front rises over a few Δx and trails a dispersive tail, and
  // the part of the pulse still behind the interface when it parts stays
  // with the upper ply (6.5 % here; momentum itself is conserved exactly).
  EXPECT_NEAR(v_upper, 0.0, 0.1 * v0);
  EXPECT_NEAR(v_lower, -v0, 0.1 * v0);
  EXPECT_NEAR(v_upper + v_lower, -v0, 1e-3 * v0) << "equal masses: the mean velocity is conserved";
  double worst = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) worst = std::max(worst, std::abs(mean_stress(ps, i)));
  std::printf("largest residual mean stress %.3f MPa\n", worst / 1e6);
  EXPECT_LT(worst, 0.2 * sigma_contact) << "a mean stress left behind at the interface";
}
