#include "solver/materials/composite.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace whipple::solver::composite {

PlyOrientation ply_orientation(double ply_angle_deg) {
  double a = std::fmod(ply_angle_deg, 180.0);
  if (a < 0) a += 180.0;
  const double tol = 1e-6;
  if (a < tol || a > 180.0 - tol) return PlyOrientation::FibreX;
  if (std::abs(a - 90.0) < tol) return PlyOrientation::FibreZ;
  throw std::invalid_argument("ply angle " + std::to_string(ply_angle_deg) +
                              " deg: a plane-strain ply must have its fibres along x (0 deg) "
                              "or along z (90 deg)");
}

LaminaStiffness lamina_stiffness(const CompositeParams& p) {
  if (!(p.E11 > 0 && p.E22 > 0 && p.G12 > 0 && p.G23 > 0))
    throw std::invalid_argument("composite moduli E11, E22, G12, G23 must be positive");
  // Inverse of the normal block of the compliance
  //   [1/E11, −ν12/E11, −ν12/E11; −ν12/E11, 1/E22, −ν23/E22; …, 1/E22]
  // in closed form; ν21 = ν12 E22/E11 by symmetry of the compliance.
  const double nu21 = p.nu12 * p.E22 / p.E11;
  const double D = 1.0 - p.nu23 - 2.0 * p.nu12 * nu21;
  if (!(D > 0 && p.nu23 < 1.0 && p.nu23 > -1.0))
    throw std::invalid_argument("composite Poisson ratios give a stiffness that is not positive definite");
  LaminaStiffness c;
  c.C11 = p.E11 * (1.0 - p.nu23) / D;
  c.C12 = p.nu12 * p.E22 / D;
  c.C22 = p.E22 * (1.0 - p.nu12 * nu21) / ((1.0 + p.nu23) * D);
  c.C23 = p.E22 * (p.nu23 + p.nu12 * nu21) / ((1.0 + p.nu23) * D);
  c.G12 = p.G12;
  c.G23 = p.G23;
  return c;
}

double max_longitudinal_modulus(const CompositeParams& p) noexcept {
  try {
    const LaminaStiffness c = lamina_stiffness(p);
    return std::max(c.C11, c.C22);
  } catch (...) {
    return 0.0;
  }
}

double in_plane_longitudinal_modulus(const CompositeParams& p, PlyOrientation o) noexcept {
  try {
    const LaminaStiffness c = lamina_stiffness(p);
    // A 90° ply's fibres run along z: both in-plane directions are transverse.
    return o == PlyOrientation::FibreX ? std::max(c.C11, c.C22) : c.C22;
  } catch (...) {
    return 0.0;
  }
}

PlyTensor to_ply(PlyOrientation o, double xx, double yy, double xy, double zz,
                 bool engineering_shear) {
  const double shear = engineering_shear ? 2.0 * xy : xy;
  if (o == PlyOrientation::FibreX) return {xx, yy, zz, shear};
  return {zz, xx, yy, shear};  // 1 = z, 2 = x, 3 = y
}

void from_ply(PlyOrientation o, const PlyTensor& t, double& xx, double& yy, double& xy, double& zz) {
  if (o == PlyOrientation::FibreX) {
    xx = t.t11; yy = t.t22; zz = t.t33;
  } else {
    zz = t.t11; xx = t.t22; yy = t.t33;
  }
  xy = t.shear;
}

double in_plane_shear_modulus(const LaminaStiffness& c, PlyOrientation o) {
  return o == PlyOrientation::FibreX ? c.G12 : c.G23;
}

double shear_weight(const CompositeParams& p, PlyOrientation o) {
  return o == PlyOrientation::FibreX ? 2.0 * p.a66 : 4.0;
}

double effective_stress(const PlyTensor& s, double w) {
  const double d = s.t22 - s.t33;
  const double two_f = d * d + w * s.shear * s.shear;  // eq. (17)
  return std::sqrt(1.5 * two_f);                       // σ̄ = sqrt(3 f)
}

double effective_strain_rate(const PlyTensor& e, double w) {
  // P⁺ of P = [[1, −1], [−1, 1]] ⊕ w is [[1, −1], [−1, 1]]/4 ⊕ 1/w.
  const double d = e.t22 - e.t33;
  const double q = 0.25 * d * d + (w > 0 ? e.shear * e.shear / w : 0.0);
  return std::sqrt(2.0 / 3.0 * q);
}

double master_A(const CompositeParams& p, double rate) {
  const double ref = p.master_reference_rate > 0 ? p.master_reference_rate : 1.0;
  const double r = std::max(rate / ref, 1.0);
  return p.master_A * std::pow(r, -p.master_rate_M);
}

double master_plastic_strain(const CompositeParams& p, double sigma_bar, double rate) {
  if (!(p.master_A > 0 && p.master_N > 0) || sigma_bar <= 0) return 0.0;
  return master_A(p, rate) * std::pow(sigma_bar, p.master_N);
}

double master_flow_stress(const CompositeParams& p, double eps_p, double rate) {
  if (!(p.master_A > 0 && p.master_N > 0)) return HUGE_VAL;  // elastic lamina
  if (eps_p <= 0) return 0.0;
  return std::pow(eps_p / master_A(p, rate), 1.0 / p.master_N);
}

double plastic_modulus(const CompositeParams& p, double sigma_bar, double rate) {
  if (!(p.master_A > 0 && p.master_N > 0)) return HUGE_VAL;
  return 1.0 / (p.master_N * master_A(p, rate) * std::pow(sigma_bar, p.master_N - 1.0));
}

bool ply_stress_rate(const LaminaStiffness& c, const CompositeParams& p, PlyOrientation o,
                     const PlyTensor& s, const PlyTensor& e, double eps_p, PlyTensor& out) {
  const double G = in_plane_shear_modulus(c, o);
  // Elastic part, C_e ε̇ (ε̇ in ply axes, engineering shear).
  out.t11 = c.C11 * e.t11 + c.C12 * (e.t22 + e.t33);
  out.t22 = c.C12 * e.t11 + c.C22 * e.t22 + c.C23 * e.t33;
  out.t33 = c.C12 * e.t11 + c.C23 * e.t22 + c.C22 * e.t33;
  out.shear = G * e.shear;
  if (!(p.master_A > 0 && p.master_N > 0)) return false;

  const double w = shear_weight(p, o);
  const double sigma_bar = effective_stress(s, w);
  if (!(sigma_bar > 0)) return false;
  // c = ∂f/∂σ (eq. 19): (0, σ22 − σ33, σ33 − σ22, w τ); a = C_e c.
  const double d = s.t22 - s.t33;
  const double a22 = (c.C22 - c.C23) * d, a33 = -a22, ash = G * w * s.shear;
  const double load = a22 * e.t22 + a33 * e.t33 + ash * e.shear;  // cᵀ C_e ε̇ = ḟ of the trial
  // Unloading is elastic; tested first, as it needs none of the powers below.
  if (!(load > 0)) return false;
  const double rate = effective_strain_rate(e, w);
  const double A = master_A(p, rate);
  // Below the flow surface left by earlier loading the ply is elastic
  // (master_flow_stress, with A computed once).
  const double flow = eps_p > 0 ? std::pow(eps_p / A, 1.0 / p.master_N) : 0.0;
  if (sigma_bar < flow * (1.0 - 1e-9)) return false;

  const double cac = 2.0 * (c.C22 - c.C23) * d * d + G * w * w * s.shear * s.shear;  // cᵀ C_e c
  // μ = 9/(4 σ̄² H_p) = (9/4) n A σ̄^(n−3), eq. (19) with the master-curve H_p.
  const double mu = 2.25 * p.master_N * A * std::pow(sigma_bar, p.master_N - 3.0);
  // (S_c + μ c cᵀ)⁻¹ = C_e − μ a aᵀ / (1 + μ cᵀ a).
  const double k = mu * load / (1.0 + mu * cac);
  out.t22 -= k * a22;
  out.t33 -= k * a33;
  out.shear -= k * ash;
  return true;
}

FailureModes max_stress_failure(const CompositeParams& p, PlyOrientation o, const PlyTensor& t) {
  FailureModes m;
  m.fibre = t.t11 >= p.Xt || (p.compressive_failure && t.t11 <= -p.Xc);
  const double shear_strength = o == PlyOrientation::FibreX ? p.S12 : p.S23;
  m.matrix = t.t22 >= p.Yt || t.t33 >= p.Yt || std::abs(t.shear) >= shear_strength ||
             (p.compressive_failure && (t.t22 <= -p.Yc || t.t33 <= -p.Yc));
  return m;
}

void limit_failed_stress(PlyOrientation o, bool fibre_failed, bool matrix_failed, PlyTensor& t) {
  if (fibre_failed) {
    t.t11 = std::min(t.t11, 0.0);
    if (o == PlyOrientation::FibreX) t.shear = 0.0;  // σ12; for 90° σ12 = σ13 = 0 already
  }
  if (matrix_failed) {
    t.t22 = std::min(t.t22, 0.0);
    t.t33 = std::min(t.t33, 0.0);
    t.shear = 0.0;
  }
}

}  // namespace whipple::solver::composite
