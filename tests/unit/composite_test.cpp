// Gr/Ep lamina (Table 2): stiffness, ply axes, the one-parameter
// visco-plastic law (12), (17)-(19) with the master curve, and the
// maximum-stress fracture, each checked against a number with its reason.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "solver/materials/composite.h"
#include "support/material_point.h"
#include "solver/physics/constitutive.h"
#include "study/input/materials_io.h"
#include <yaml-cpp/yaml.h>

using namespace whipple::solver;
using whipple::test_support::MaterialPoint;
using whipple::test_support::VelocityGradient;
namespace cm = whipple::solver::composite;

namespace {

// Table 2 with the master curve of docs/materials.md.
Material grep() {
  Material m;
  m.name = "grep";
  m.specific_heat = 1000.0;              // 1.00 J/(g K)
  m.eos = {1600.0, 4690.0, 1.57, 0.87};  // ρ0, c0, ξ, Γ
  m.strength = StrengthModel::Orthotropic;
  CompositeParams& c = m.composite;
  c.E11 = 139e9; c.E22 = 9.85e9; c.G12 = 5.25e9; c.G23 = 3.8e9; c.nu12 = 0.25; c.nu23 = 0.38;
  c.a66 = 1.4;
  c.master_A = 8.96e-26; c.master_N = 2.7; c.master_rate_M = 0.08; c.master_reference_rate = 1e-3;
  c.Xt = c.Xc = 1.45e9; c.Yt = 0.26e9; c.Yc = 1.03e9; c.S12 = c.S23 = 0.465e9;
  return m;
}

Material grep_unbreakable() {
  Material m = grep();
  CompositeParams& c = m.composite;
  c.Xt = c.Xc = c.Yt = c.Yc = c.S12 = c.S23 = 1e30;
  return m;
}

}  // namespace

TEST(CompositeStiffness, Table2GivesHandComputedPlaneStrainStiffness) {
  const cm::LaminaStiffness c = cm::lamina_stiffness(grep().composite);
  // By hand, ν21 = ν12 E22/E11 = 0.017716, D = 1 − ν23 − 2 ν12 ν21 = 0.611142:
  // C11 = E11 (1 − ν23)/D, C12 = ν12 E22/D, C22 = E22 (1 − ν12 ν21)/((1 + ν23) D),
  // C23 = E22 (ν23 + ν12 ν21)/((1 + ν23) D).
  EXPECT_NEAR(c.C11, 141.0147e9, 1e5);
  EXPECT_NEAR(c.C12, 4.02934e9, 1e4);
  EXPECT_NEAR(c.C22, 11.62752e9, 1e4);
  EXPECT_NEAR(c.C23, 4.48984e9, 1e4);
  EXPECT_DOUBLE_EQ(c.G12, 5.25e9);
  EXPECT_DOUBLE_EQ(c.G23, 3.8e9);
  // Independently: C times the compliance of the engineering constants is I.
  const CompositeParams& p = grep().composite;
  Eigen::Matrix3d S, C;
  S << 1 / p.E11, -p.nu12 / p.E11, -p.nu12 / p.E11, -p.nu12 / p.E11, 1 / p.E22, -p.nu23 / p.E22,
      -p.nu12 / p.E11, -p.nu23 / p.E22, 1 / p.E22;
  C << c.C11, c.C12, c.C12, c.C12, c.C22, c.C23, c.C12, c.C23, c.C22;
  EXPECT_LT((S * C - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  // Transverse isotropy: C22 − C23 = E22 / (1 + ν23).
  EXPECT_NEAR(c.C22 - c.C23, p.E22 / (1 + p.nu23), 1.0);
}

TEST(CompositeStiffness, RejectsConstantsThatAreNotPositiveDefinite) {
  CompositeParams p = grep().composite;
  p.nu23 = 1.2;
  EXPECT_THROW(cm::lamina_stiffness(p), std::invalid_argument);
  EXPECT_EQ(cm::max_longitudinal_modulus(p), 0.0);
}

TEST(CompositePlyAxes, ZeroAndNinetyDegreesMapTheAxes) {
  EXPECT_EQ(cm::ply_orientation(0), cm::PlyOrientation::FibreX);
  EXPECT_EQ(cm::ply_orientation(180), cm::PlyOrientation::FibreX);
  EXPECT_EQ(cm::ply_orientation(-180), cm::PlyOrientation::FibreX);
  EXPECT_EQ(cm::ply_orientation(90), cm::PlyOrientation::FibreZ);
  EXPECT_EQ(cm::ply_orientation(-90), cm::PlyOrientation::FibreZ);
  EXPECT_EQ(cm::ply_orientation(270), cm::PlyOrientation::FibreZ);
  EXPECT_THROW(cm::ply_orientation(45), std::invalid_argument);

  // 0°: 1 = x, 2 = y, 3 = z. 90°: 1 = z, 2 = x, 3 = y. σ_xy is σ12 or σ23.
  const cm::PlyTensor a = cm::to_ply(cm::PlyOrientation::FibreX, 1, 2, 3, 4);
  EXPECT_EQ(a.t11, 1); EXPECT_EQ(a.t22, 2); EXPECT_EQ(a.t33, 4); EXPECT_EQ(a.shear, 3);
  const cm::PlyTensor b = cm::to_ply(cm::PlyOrientation::FibreZ, 1, 2, 3, 4);
  EXPECT_EQ(b.t11, 4); EXPECT_EQ(b.t22, 1); EXPECT_EQ(b.t33, 2); EXPECT_EQ(b.shear, 3);
  EXPECT_EQ(cm::to_ply(cm::PlyOrientation::FibreZ, 1, 2, 3, 4, true).shear, 6);  // γ = 2 ε_xy
  double xx, yy, xy, zz;
  cm::from_ply(cm::PlyOrientation::FibreZ, b, xx, yy, xy, zz);
  EXPECT_EQ(xx, 1); EXPECT_EQ(yy, 2); EXPECT_EQ(xy, 3); EXPECT_EQ(zz, 4);

  // The fibre of a 0° ply is along x, of a 90° ply along z: a pure
  // elastic strain rate along x is the fibre's for 0°, transverse for 90°.
  const Material m = grep();
  const cm::LaminaStiffness c = cm::lamina_stiffness(m.composite);
  for (auto o : {cm::PlyOrientation::FibreX, cm::PlyOrientation::FibreZ}) {
    cm::PlyTensor r;
    cm::ply_stress_rate(c, m.composite, o, {}, cm::to_ply(o, 1.0, 0, 0, 0, true), 0, r);
    double rxx, ryy, rxy, rzz;
    cm::from_ply(o, r, rxx, ryy, rxy, rzz);
    EXPECT_NEAR(rxx, o == cm::PlyOrientation::FibreX ? c.C11 : c.C22, 1.0);
    EXPECT_NEAR(rzz, o == cm::PlyOrientation::FibreX ? c.C12 : c.C12, 1.0);
    EXPECT_NEAR(ryy, o == cm::PlyOrientation::FibreX ? c.C12 : c.C23, 1.0);
  }

  // A composite layer at 45° is refused by the solver with the layer's name.
  MaterialPoint mp(m, 45.0);
  EXPECT_THROW(mp.step({1.0, 0, 0, 0}, 1e-9), std::invalid_argument);
}

TEST(CompositeYield, EffectiveStressOfEquation17) {
  const double a66 = 1.4, w0 = 2 * a66, w90 = 4.0;
  // In-plane shear of a 0° ply: 2f = 2 a66 σ12², σ̄ = sqrt(3 a66) |σ12|.
  EXPECT_NEAR(cm::effective_stress({0, 0, 0, 100e6}, w0), std::sqrt(3 * a66) * 100e6, 1.0);
  // Transverse uniaxial σ22: σ̄ = sqrt(3/2) σ22; hydrostatic stress adds nothing.
  EXPECT_NEAR(cm::effective_stress({0, 100e6, 0, 0}, w0), std::sqrt(1.5) * 100e6, 1.0);
  EXPECT_NEAR(cm::effective_stress({-5e9, 95e6, -5e6, 0}, w0), std::sqrt(1.5) * 100e6, 1.0);
  // σ23 of a 90° ply: 2f = 4 σ23², σ̄ = sqrt(6) |σ23|.
  EXPECT_NEAR(cm::effective_stress({0, 0, 0, 100e6}, w90), std::sqrt(6.0) * 100e6, 1.0);
  // The conjugate rate of a plastic flow ε̇p = λ̇ ∂f/∂σ is (2/3) σ̄ λ̇ (σ̄ ε̄̇p = σ:ε̇p).
  const cm::PlyTensor s{0, 80e6, -20e6, 60e6};
  const double lam = 1e-12;
  const cm::PlyTensor ep{0, lam * (s.t22 - s.t33), lam * (s.t33 - s.t22), lam * w0 * s.shear};
  EXPECT_NEAR(cm::effective_strain_rate(ep, w0), 2.0 / 3.0 * cm::effective_stress(s, w0) * lam,
              1e-9 * lam * 1e8);
}

TEST(CompositeFlow, StressRateInvertsTheElastoPlasticComplianceOfEquation12) {
  // The Sherman-Morrison rate against an explicit inverse of S_c + μ c cᵀ.
  const Material m = grep();
  const CompositeParams& p = m.composite;
  const cm::LaminaStiffness c = cm::lamina_stiffness(p);
  for (auto o : {cm::PlyOrientation::FibreX, cm::PlyOrientation::FibreZ}) {
    const double G = cm::in_plane_shear_modulus(c, o), w = cm::shear_weight(p, o);
    const cm::PlyTensor s{-50e6, 120e6, -30e6, 90e6};
    const cm::PlyTensor e{2e2, 1e3, -4e2, 3e3};  // engineering shear rate
    cm::PlyTensor r;
    ASSERT_TRUE(cm::ply_stress_rate(c, p, o, s, e, 0.0, r));

    Eigen::Matrix4d Ce = Eigen::Matrix4d::Zero();
    Ce.topLeftCorner<3, 3>() << c.C11, c.C12, c.C12, c.C12, c.C22, c.C23, c.C12, c.C23, c.C22;
    Ce(3, 3) = G;
    const double sb = cm::effective_stress(s, w);
    const double rate = cm::effective_strain_rate(e, w);
    const double mu = 9.0 / (4.0 * sb * sb * cm::plastic_modulus(p, sb, rate));  // eq. (19)
    const Eigen::Vector4d cv(0, s.t22 - s.t33, s.t33 - s.t22, w * s.shear);     // ∂f/∂σ
    const Eigen::Matrix4d Ssp = Ce.inverse() + mu * cv * cv.transpose();       // eq. (18)
    const Eigen::Vector4d expect = Ssp.inverse() * Eigen::Vector4d(e.t11, e.t22, e.t33, e.shear);
    EXPECT_NEAR(r.t11, expect(0), 1e-9 * expect.norm());
    EXPECT_NEAR(r.t22, expect(1), 1e-9 * expect.norm());
    EXPECT_NEAR(r.t33, expect(2), 1e-9 * expect.norm());
    EXPECT_NEAR(r.shear, expect(3), 1e-9 * expect.norm());
    // The fibre direction stays elastic (C¹ = 0): σ̇11 is exactly C_e ε̇'s.
    // It differs from C_e ε̇ only through the plastic transverse strains.
    EXPECT_LT(r.shear, G * e.shear);

    // Unloading (the trial would lower f) is elastic.
    const cm::PlyTensor back{-e.t11, -e.t22, -e.t33, -e.shear};
    EXPECT_FALSE(cm::ply_stress_rate(c, p, o, s, back, 0.0, r));
    EXPECT_NEAR(r.shear, -G * e.shear, 1e-6);
    // Below the flow surface left by earlier plastic strain it is elastic too.
    const double eps_high = cm::master_plastic_strain(p, 2 * sb, rate);
    EXPECT_FALSE(cm::ply_stress_rate(c, p, o, s, e, eps_high, r));
  }
}

namespace {

// Drives a material point at constant L to a strain and samples, at each
// sampled step, the effective stress and the effective plastic strain that the
// kinematics give: ε_p = ε − S_c σ on the components that flow. Only
// σ22 − σ33 and the in-plane shear enter, so the EOS's hydrostatic part
// (nonlinear and thermal) cannot bias the measurement.
struct CurvePoint { double sigma_bar, eps_p_kinematic, eps_p_state; };

std::vector<CurvePoint> drive(const Material& m, VelocityGradient L, double rate_scale,
                              double final_strain, int steps) {
  MaterialPoint mp(m, 0.0);
  const CompositeParams& p = m.composite;
  const double dt = final_strain / rate_scale / steps;
  const double w = 2 * p.a66;
  std::vector<CurvePoint> out;
  for (int k = 1; k <= steps; ++k) {
    mp.step(L, dt);
    if (k % (steps / 20) != 0) continue;
    // 0° ply: 2 = y, 3 = z (ε_zz = 0), shear σ12 = σ_xy, γ12 = 2 ε_xy.
    const double d_sigma = mp.sigma_yy() - mp.sigma_zz();
    const double d_eps_p = mp.strain_yy() - (1 + p.nu23) / p.E22 * d_sigma;  // S22 − S23
    const double gamma_p = 2 * mp.strain_xy() - mp.sigma_xy() / p.G12;
    const double eps_bar = std::sqrt(2.0 / 3.0 * (0.25 * d_eps_p * d_eps_p + gamma_p * gamma_p / w));
    const cm::PlyTensor s{0, d_sigma, 0, mp.sigma_xy()};
    out.push_back({cm::effective_stress(s, w), eps_bar, mp.eps_p()});
  }
  return out;
}

// Transverse tension across the fibres of a 0° ply (uniaxial strain ε_yy) and
// in-plane shear (pure shear, no spin), each at an effective strain rate ε̄̇.
VelocityGradient transverse(double eps_bar_rate) { return {0, 0, 0, std::sqrt(6.0) * eps_bar_rate}; }
VelocityGradient shear(double eps_bar_rate, double a66) {
  const double gdot = std::sqrt(3 * a66) * eps_bar_rate;  // ε̄̇ = γ̇ / sqrt(3 a66)
  return {0, 0.5 * gdot, 0.5 * gdot, 0};
}

void expect_on_master_curve(const Material& m, const std::vector<CurvePoint>& pts, double rate,
                            const char* what) {
  int checked = 0;
  for (const auto& q : pts) {
    if (q.eps_p_kinematic < 2e-3) continue;  // where plastic strain is well above round-off
    const double expect = cm::master_plastic_strain(m.composite, q.sigma_bar, rate);
    EXPECT_NEAR(q.eps_p_kinematic, expect, 0.02 * expect)
        << what << " at σ̄ = " << q.sigma_bar << " Pa, rate " << rate;
    EXPECT_NEAR(q.eps_p_state, q.eps_p_kinematic, 0.02 * q.eps_p_kinematic) << what;
    ++checked;
  }
  EXPECT_GE(checked, 5) << what << ": too few points in the plastic range";
}

}  // namespace

TEST(CompositeMasterCurve, TransverseTensionAndShearFollowTheMasterCurveAtTwoRates) {
  const Material m = grep_unbreakable();
  const double slow = 10.0, fast = 1e4;  // effective strain rates, 1/s
  for (double rate : {slow, fast}) {
    expect_on_master_curve(m, drive(m, transverse(rate), std::sqrt(6.0) * rate, 0.08, 8000), rate,
                           "transverse tension");
    expect_on_master_curve(m, drive(m, shear(rate, 1.4), std::sqrt(4.2) * rate, 0.25, 8000), rate,
                           "in-plane shear");
  }
  // Rate dependence: at the same effective stress the fast curve has
  // (1e4/10)^(−M) = 1000^(−0.08) = 0.575 times the plastic strain of the slow one.
  const auto a = drive(m, shear(slow, 1.4), std::sqrt(4.2) * slow, 0.25, 8000);
  const auto b = drive(m, shear(fast, 1.4), std::sqrt(4.2) * fast, 0.25, 8000);
  // Both curves interpolated (log-log: a power law is a line) at one σ̄ that both reach.
  auto eps_at = [](const std::vector<CurvePoint>& c, double sb) {
    for (std::size_t k = 1; k < c.size(); ++k)
      if (c[k - 1].sigma_bar <= sb && c[k].sigma_bar >= sb && c[k - 1].eps_p_kinematic > 0) {
        const double t = std::log(sb / c[k - 1].sigma_bar) / std::log(c[k].sigma_bar / c[k - 1].sigma_bar);
        return c[k - 1].eps_p_kinematic * std::pow(c[k].eps_p_kinematic / c[k - 1].eps_p_kinematic, t);
      }
    return std::nan("");
  };
  const double sb = 0.95 * std::min(a.back().sigma_bar, b.back().sigma_bar);
  const double eps_slow = eps_at(a, sb), eps_fast = eps_at(b, sb);
  ASSERT_TRUE(std::isfinite(eps_slow) && std::isfinite(eps_fast)) << "σ̄ = " << sb;
  EXPECT_GT(eps_fast, 2e-3) << "compare where plastic strain is well resolved";
  EXPECT_NEAR(eps_fast / eps_slow, std::pow(1000.0, -0.08), 0.03 * 0.575);
  // And the fast ply is stronger at the same strain.
  EXPECT_GT(b.back().sigma_bar, 1.15 * a.back().sigma_bar);
}

TEST(CompositeFracture, ZeroDegreePlyPulledAlongTheFibresFailsAtXt) {
  const Material m = grep();
  MaterialPoint mp(m, 0.0);
  const double rate = 100.0, dt = 1e-8;  // Δε = 1e-6 per step: σ11 rises 0.14 MPa a step
  double peak = 0, strain_at_failure = 0;
  for (int k = 0; k < 20000 && !(mp.flags() & kFibreFailed); ++k) {
    peak = std::max(peak, mp.sigma_xx());
    mp.step({rate, 0, 0, 0}, dt);
    strain_at_failure = mp.strain_xx();
  }
  ASSERT_TRUE(mp.flags() & kFibreFailed);
  EXPECT_FALSE(mp.flags() & kMatrixFailed) << "σ22 = C12 ε11 ≈ 41 MPa is far below Yt";
  EXPECT_NEAR(peak, 1.45e9, 0.01 * 1.45e9) << "σ11 at fibre failure";
  // Linear to failure along the fibres: ε = Xt / C11 (uniaxial strain).
  EXPECT_NEAR(strain_at_failure, 1.45e9 / cm::lamina_stiffness(m.composite).C11, 0.01 * 0.0103);

  // Pulled further, with some shear: σ11 carries no tension, σ12 stays zero.
  for (int k = 0; k < 2000; ++k) {
    mp.step({rate, 20.0, 20.0, 0}, dt);
    EXPECT_LE(mp.sigma_xx(), 0.0);
    EXPECT_EQ(mp.sigma_xy(), 0.0);
  }
  // Compression comes back: reversing by Δε = 2e-3 gives σ11 ≈ −C11 Δε.
  for (int k = 0; k < 2000; ++k) mp.step({-rate, 0, 0, 0}, dt);
  const double C11 = cm::lamina_stiffness(m.composite).C11;
  EXPECT_NEAR(mp.sigma_xx(), -C11 * 2e-3, 0.05 * C11 * 2e-3);
  EXPECT_FALSE(mp.flags() & kFailed);
}

TEST(CompositeFracture, TransverseTensionFailsTheMatrixAtYt) {
  // A 90° ply pulled along x: x is transverse (2), σ22 = C22 ε before Yt.
  const Material m = grep();
  MaterialPoint mp(m, 90.0);
  double peak = 0;
  for (int k = 0; k < 40000 && !(mp.flags() & kMatrixFailed); ++k) {
    peak = std::max(peak, mp.sigma_xx());
    mp.step({100.0, 0, 0, 0}, 1e-8);
  }
  ASSERT_TRUE(mp.flags() & kMatrixFailed);
  EXPECT_FALSE(mp.flags() & kFibreFailed);
  EXPECT_NEAR(peak, 0.26e9, 0.01 * 0.26e9);
  // After matrix failure: no transverse tension, no shear; the fibre (σ_zz) still carries load.
  for (int k = 0; k < 200; ++k) mp.step({100.0, 50.0, 50.0, 0}, 1e-8);
  EXPECT_LE(mp.sigma_xx(), 0.0);
  EXPECT_LE(mp.sigma_yy(), 0.0);
  EXPECT_EQ(mp.sigma_xy(), 0.0);
  EXPECT_GT(mp.sigma_zz(), 0.0) << "σ11 = C12 (ε22 + ε33) of the intact fibres";
}

TEST(CompositeFracture, FibreAndMatrixFailureTogetherFractureThePly) {
  // 0° ply compressed along the fibres past Xc, then pulled across them past Yt.
  const Material m = grep();
  MaterialPoint mp(m, 0.0);
  for (int k = 0; k < 20000 && !(mp.flags() & kFibreFailed); ++k) mp.step({-100.0, 0, 0, 0}, 1e-8);
  ASSERT_TRUE(mp.flags() & kFibreFailed) << "σ11 ≤ −Xc";
  EXPECT_FALSE(mp.flags() & kFailed);
  for (int k = 0; k < 60000 && !(mp.flags() & kMatrixFailed); ++k) mp.step({0, 0, 0, 100.0}, 1e-8);
  ASSERT_TRUE(mp.flags() & kMatrixFailed);
  EXPECT_TRUE(mp.flags() & kFailed);
  EXPECT_EQ(mp.sigma_xy(), 0.0);
  EXPECT_GE(mp.pressure(), 0.0) << "a fractured ply takes no tension";
}

TEST(CompositeTimeStep, SignalSpeedIsTheFibreLongitudinalSpeed) {
  // At rest the fastest wave of the ply runs along the fibres at sqrt(C11/ρ0).
  const Material m = grep();
  MaterialPoint mp(m, 0.0);
  const double expect = std::sqrt(141.0147e9 / 1600.0);  // 9388 m/s
  EXPECT_NEAR(signal_speed(mp.particles(), mp.model(), 0), expect, 1e-3 * expect);
}

TEST(CompositeTimeStep, ANinetyDegreePlyHasOnlyTransverseWavesInThePlane) {
  // Fibres along z: both in-plane directions are transverse, C22 = 11.6 GPa,
  // below the EOS's a1 = ρ0 c0² = 35.2 GPa, so nothing adds to the EOS's c.
  const Material m = grep();
  MaterialPoint mp(m, 90.0);
  EXPECT_DOUBLE_EQ(signal_speed(mp.particles(), mp.model(), 0), mp.particles().c[0]);
}

TEST(CompositeTimeStep, ACrackedPlyThatOpenedUpKeepsItsWaveSpeedBounded) {
  // A 0° ply whose matrix has cracked, opened to ρ0/8: its stored stiffness
  // is (ρ/ρ0)(C11 − a1), so its wave-speed share is (C11 − a1)/ρ0, as at
  // rest, not (C11 − a1)/ρ (eight times larger).
  const Material m = grep();
  MaterialPoint mp(m, 0.0);
  ParticleSet ps = mp.particles();
  ps.rho[0] = m.eos.rho0 / 8;
  ps.flags[0] |= kMatrixFailed;
  update_eos(ps, mp.model());
  const double a1 = m.eos.rho0 * m.eos.c0 * m.eos.c0;
  const double share = (141.0147e9 - a1) / m.eos.rho0;
  EXPECT_NEAR(signal_speed(ps, mp.model(), 0), std::sqrt(ps.c[0] * ps.c[0] + share), 1e-3 * std::sqrt(share));
  // Intact at the same density (not a state the lamina reaches) it would not be scaled.
  ps.flags[0] = 0;
  EXPECT_NEAR(signal_speed(ps, mp.model(), 0), std::sqrt(ps.c[0] * ps.c[0] + 8 * share), 1e-3 * std::sqrt(share));
}

TEST(CompositeSplit, UniaxialStrainAcrossTheFibresFollowsEachSplit) {
  // A 0° ply compressed across its fibres (ε_yy only, 1e-5, elastic; the
  // master curve's plastic strain at these stresses is ~1e-17).
  // linear_bulk: σ = C ε exactly, σ_yy = C22 ε, σ_xx = C12 ε.
  // deviatoric: the stored stress is the deviator of C ε, whose mean here is
  // m ε with m = (C12 + C22 + C23)/3 = 6.72 GPa, and the EOS carries the mean
  // stress with its own modulus a1 = ρ0 c0² (35.2 GPa): σ_yy = (C22 − m + a1) ε
  // and σ_xx = (C12 − m + a1) ε.
  const cm::LaminaStiffness c = cm::lamina_stiffness(grep().composite);
  const double m_row = (c.C12 + c.C22 + c.C23) / 3.0;
  const double a1 = 1600.0 * 4690.0 * 4690.0;
  const double eps = -1e-5;
  for (auto split : {CompositeParams::EosSplit::LinearBulk, CompositeParams::EosSplit::Deviatoric}) {
    Material m = grep();
    m.composite.eos_split = split;
    MaterialPoint mp(m, 0.0);
    for (int k = 0; k < 100; ++k) mp.step({0, 0, 0, eps / (100 * 1e-9)}, 1e-9);
    const bool dev = split == CompositeParams::EosSplit::Deviatoric;
    const double Myy = dev ? c.C22 - m_row + a1 : c.C22, Mxx = dev ? c.C12 - m_row + a1 : c.C12;
    EXPECT_NEAR(mp.sigma_yy() / eps, Myy, 2e-3 * Myy) << (dev ? "deviatoric" : "linear_bulk");
    EXPECT_NEAR(mp.sigma_xx() / eps, Mxx, 2e-3 * Myy) << (dev ? "deviatoric" : "linear_bulk");
  }
  // The deviatoric split's wave across the fibres: sqrt(40.1 GPa / ρ0) = 5.0 km/s
  // against Table 2's 2.70 km/s.
  EXPECT_NEAR(std::sqrt((c.C22 - m_row + a1) / 1600.0), 5007.0, 10.0);
}

TEST(CompositeData, TemplateGrEpIsTheVerifiedLamina) {
  // templates/materials.yaml must carry the values these tests verify.
  const auto lib = whipple::study::load_material_library(whipple::study::default_materials_path());
  const int k = lib.find("gr_ep");
  ASSERT_GE(k, 0) << "templates/materials.yaml has no gr_ep";
  const Material& y = lib.materials[k];
  const Material t = grep();
  EXPECT_EQ(y.strength, StrengthModel::Orthotropic);
  const CompositeParams &a = y.composite, &b = t.composite;
  for (auto [u, v] : {std::pair{a.E11, b.E11}, {a.E22, b.E22}, {a.G12, b.G12}, {a.G23, b.G23},
                      {a.nu12, b.nu12}, {a.nu23, b.nu23}, {a.a66, b.a66}, {a.master_A, b.master_A},
                      {a.master_N, b.master_N}, {a.master_rate_M, b.master_rate_M},
                      {a.master_reference_rate, b.master_reference_rate}, {a.Xt, b.Xt},
                      {a.Xc, b.Xc}, {a.Yt, b.Yt}, {a.Yc, b.Yc}, {a.S12, b.S12}, {a.S23, b.S23},
                      {y.eos.rho0, t.eos.rho0}, {y.eos.c0, t.eos.c0}, {y.eos.xi, t.eos.xi},
                      {y.eos.gamma, t.eos.gamma}, {y.specific_heat, t.specific_heat}})
    EXPECT_NEAR(u, v, 1e-9 * std::abs(v));
  EXPECT_TRUE(a.compressive_failure);
  EXPECT_EQ(a.eos_split, CompositeParams::EosSplit::LinearBulk) << "Table 2's stiffness at small strain";
}

TEST(CompositeData, CalibratedLaminateIsTable2WithItsStrengthsScaled) {
  // gr_ep_calibrated is what templates/studies/calibrate_laminate.yaml ran as
  // `materials.gr_ep.failure.scale=0.2125` (3 km/s SP, 4 km/s P at default,
  // docs/materials.md "Strength scale"): Table 2 in every property but the
  // six maximum-stress strengths, which carry that scale. Anything else would
  // make its verdicts different from the calibration's runs.
  const auto lib = whipple::study::load_material_library(whipple::study::default_materials_path());
  const int k2 = lib.find("gr_ep"), kc = lib.find("gr_ep_calibrated");
  ASSERT_GE(k2, 0);
  ASSERT_GE(kc, 0) << "templates/materials.yaml has no gr_ep_calibrated";
  const Material &t = lib.materials[k2], &c = lib.materials[kc];
  const CompositeParams &a = c.composite, &b = t.composite;
  constexpr double kScale = 0.2125;
  for (auto [u, v] : {std::pair{a.Xt, b.Xt}, {a.Xc, b.Xc}, {a.Yt, b.Yt}, {a.Yc, b.Yc}, {a.S12, b.S12}, {a.S23, b.S23}})
    EXPECT_NEAR(u, kScale * v, 1e-12 * v);
  for (auto [u, v] : {std::pair{a.E11, b.E11}, {a.E22, b.E22}, {a.G12, b.G12}, {a.G23, b.G23}, {a.nu12, b.nu12},
                      {a.nu23, b.nu23}, {a.a66, b.a66}, {a.master_A, b.master_A}, {a.master_N, b.master_N},
                      {a.master_rate_M, b.master_rate_M}, {a.master_reference_rate, b.master_reference_rate},
                      {c.eos.rho0, t.eos.rho0}, {c.eos.c0, t.eos.c0}, {c.eos.xi, t.eos.xi},
                      {c.eos.gamma, t.eos.gamma}, {c.specific_heat, t.specific_heat},
                      {c.jc.room_temperature, t.jc.room_temperature}})
    EXPECT_EQ(u, v);
  EXPECT_EQ(c.strength, t.strength);
  EXPECT_EQ(a.compressive_failure, b.compressive_failure);
  EXPECT_EQ(a.eos_split, b.eos_split);
  const YAML::Node file = YAML::LoadFile(whipple::study::default_materials_path());
  EXPECT_NE(file["materials"]["gr_ep_calibrated"]["description"].as<std::string>().find("calibrated"),
            std::string::npos)
      << "labelled as calibrated";
}
