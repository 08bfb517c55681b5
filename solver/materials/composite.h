#pragma once
// Gr/Ep lamina: transversely isotropic elasticity (Table 2), the strain-rate
// dependent one-parameter visco-plasticity of section 2.2.2 / 2.3.2
// (eqs. 12, 17-19) with the total stress model for H_p, and the
// maximum-stress fracture criteria. Plain functions of their inputs, in the
// ply's material axes (1 = fibre, 2 and 3 transverse); docs/materials.md gives
// the data and the choices.
//
// Plane strain (x along the wall, y through the thickness, ε_zz = 0) leaves
// two ply orientations whose axes coincide with the global ones:
//   0°: 1 = x, 2 = y, 3 = z; the in-plane shear σ_xy is σ12.
//   90°: 1 = z, 2 = x, 3 = y; the in-plane shear σ_xy is σ23.
// In both, the other two shear stresses vanish identically (their strain
// rates are zero and eq. (12) does not couple them to the rest while they are
// zero), so a ply state is four numbers: σ11, σ22, σ33 and the in-plane shear τ.
#include "solver/materials/material.h"

namespace whipple::solver::composite {

enum class PlyOrientation { FibreX, FibreZ };

// 0° (mod 180°) → FibreX, 90° (mod 180°) → FibreZ. Any other angle would put
// the fibre obliquely in the x-z plane and couple the out-of-plane shears,
// which a plane-strain particle does not carry: std::invalid_argument.
PlyOrientation ply_orientation(double ply_angle_deg);

// Elastic stiffness of the lamina in material axes from the engineering
// constants of Table 2 (Voigt order 11, 22, 33; C13 = C12, C33 = C22 by
// transverse isotropy). G12 and G23 are Table 2's shear moduli as printed.
struct LaminaStiffness {
  double C11 = 0, C12 = 0, C22 = 0, C23 = 0, G12 = 0, G23 = 0;
};
// Throws std::invalid_argument if the constants are not positive definite.
LaminaStiffness lamina_stiffness(const CompositeParams& p);
// max(C11, C22): the stiffest longitudinal (uniaxial-strain) modulus, for the
// time step; 0 for constants that are not positive definite (never throws).
double max_longitudinal_modulus(const CompositeParams& p) noexcept;
// The stiffest uniaxial-strain modulus within the x-y plane of a ply of
// orientation o: max(C11, C22) for 0°, C22 for 90° (fibres along z). What a
// plane-strain wave in that ply can see; 0 if not positive definite.
double in_plane_longitudinal_modulus(const CompositeParams& p, PlyOrientation o) noexcept;

// A symmetric in-plane tensor in ply axes: normal components and the
// in-plane shear (σ12 for 0°, σ23 for 90°; engineering strain rate γ̇ for
// strain-rate tensors).
struct PlyTensor {
  double t11 = 0, t22 = 0, t33 = 0, shear = 0;
};

// Global (xx, yy, xy, zz) → ply axes and back. For strain rates pass the
// tensor shear ε_xy; to_ply returns the engineering γ = 2 ε_xy when
// engineering_shear is set.
PlyTensor to_ply(PlyOrientation o, double xx, double yy, double xy, double zz,
                 bool engineering_shear = false);
void from_ply(PlyOrientation o, const PlyTensor& t, double& xx, double& yy, double& xy, double& zz);

// Shear modulus of the in-plane shear: G12 for 0°, G23 for 90°.
double in_plane_shear_modulus(const LaminaStiffness& c, PlyOrientation o);
// Weight w of the in-plane shear in eq. (17), 2f = (σ22 − σ33)² + w τ²:
// w = 2 a66 for τ = σ12 (0°) and w = 4 for τ = σ23 (90°).
double shear_weight(const CompositeParams& p, PlyOrientation o);

// Effective stress σ̄ = sqrt(3 f) of eq. (17); hydrostatic stress does not
// enter (only σ22 − σ33 and shears do).
double effective_stress(const PlyTensor& stress, double w);

// Effective strain rate conjugate to σ̄: sqrt(2/3 ε̇ᵀ P⁺ ε̇) with P the
// matrix of eq. (17) (f = ½ σᵀPσ); for a purely plastic rate it is the
// effective plastic strain rate of eq. (19). Engineering shear rate in t.shear.
double effective_strain_rate(const PlyTensor& strain_rate, double w);

// Total stress model (docs/materials.md): ε̄p = A(ε̄̇) σ̄^n with
// A = A0 (ε̄̇/ε̇_ref)^(−M), rates below ε̇_ref taken as ε̇_ref.
double master_A(const CompositeParams& p, double effective_rate);
double master_plastic_strain(const CompositeParams& p, double sigma_bar, double effective_rate);
// The effective stress at which the master curve reaches eps_p: the current
// flow surface of a particle that has accumulated eps_p.
double master_flow_stress(const CompositeParams& p, double eps_p, double effective_rate);
// H_p = dσ̄/dε̄p at constant rate, 1 / (n A σ̄^(n−1)).
double plastic_modulus(const CompositeParams& p, double sigma_bar, double effective_rate);

// Stress rate in ply axes from eq. (12): σ̇ = (S_c + S_p)⁻¹ ε̇ when the state
// lies on its flow surface (σ̄ ≥ master_flow_stress(eps_p)) and loads
// (the elastic trial raises f); σ̇ = C_e ε̇ otherwise. S_p = μ c cᵀ with
// c = ∂f/∂σ and μ = 9 / (4 σ̄² H_p), eqs. (18)-(19); the inverse is taken by
// Sherman-Morrison, so no matrix is inverted. `stress` may be the stored part
// s: f and c do not see the hydrostatic part. Returns whether it flowed.
bool ply_stress_rate(const LaminaStiffness& c, const CompositeParams& p, PlyOrientation o,
                     const PlyTensor& stress, const PlyTensor& strain_rate, double eps_p,
                     PlyTensor& stress_rate);

// Maximum-stress criteria on the total stress in ply axes (Table 2).
struct FailureModes {
  bool fibre = false;   // σ11 ≥ Xt, or σ11 ≤ −Xc with compressive_failure
  bool matrix = false;  // σ22 or σ33 ≥ Yt (≤ −Yc), |σ12| ≥ S12, |σ23| ≥ S23
};
FailureModes max_stress_failure(const CompositeParams& p, PlyOrientation o, const PlyTensor& total);

// What a failed ply still carries (total stress, ply axes): after fibre
// failure σ11 ≤ 0 and σ12 = σ13 = 0; after matrix failure σ22, σ33 ≤ 0 and
// every shear zero.
void limit_failed_stress(PlyOrientation o, bool fibre_failed, bool matrix_failed, PlyTensor& total);

}  // namespace whipple::solver::composite
