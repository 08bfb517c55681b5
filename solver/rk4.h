#pragma once
// The Butcher tableau of classical fourth-order Runge-Kutta (section 2.5,
// step 1): stage k is evaluated at Y0 + c_k Δt K_{k-1}, and the step is
// Y0 + Δt Σ w_k K_k. The solver's integrator and the single material point
// of the constitutive tests (tests/support/material_point.h) both read it.

namespace whipple::solver::rk4 {

inline constexpr double kStageOffset[4] = {0.0, 0.5, 0.5, 1.0};  // c_k
inline constexpr double kWeight[4] = {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0};  // w_k

}  // namespace whipple::solver::rk4
