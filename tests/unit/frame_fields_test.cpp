// The frames' derived fields (docs/input.md "Output"): the von Mises stress
// is an invariant of the total stress's deviator, so it does not depend on
// the hydrostatic part a particle's stored stress carries.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/output/vtk_writer.h"

using whipple::solver::output::von_mises_stress;

TEST(FrameFields, VonMisesOfUniaxialStressIsItsMagnitude) {
  // A metal under uniaxial σ_xx = S in plane strain's stored form: the
  // deviator s = (2S/3, −S/3, −S/3); σ_vm = |S|.
  const double S = 300e6;
  EXPECT_NEAR(von_mises_stress(2 * S / 3, -S / 3, -S / 3, 0.0), S, 1e-9 * S);
  // Pure shear τ: σ_vm = √3 τ.
  EXPECT_NEAR(von_mises_stress(0, 0, 0, 100e6), std::sqrt(3.0) * 100e6, 1e-6);
}

TEST(FrameFields, VonMisesOfALaminaIgnoresThePressureItsStoredStressCarries) {
  // A lamina stores s = σ + Pδ (docs/materials.md): the same total uniaxial
  // σ_xx = 49 MPa with an EOS pressure of −47.9 GPa (a state seen in the fine
  // wall run, docs/wall_measurements.md) still reads 49 MPa, where √(3 J2)
  // of the stored stress itself would read 101.6 GPa, the pressure's.
  const double S = 49e6, P = -47.9e9;
  EXPECT_NEAR(von_mises_stress(S + P, P, P, 0.0), S, 1e-6 * S);
  const double with_shear = von_mises_stress(S + P, P, P, 20e6);
  EXPECT_NEAR(with_shear, std::sqrt(S * S + 3 * 20e6 * 20e6), 1e-6 * S);
}
