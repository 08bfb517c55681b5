#pragma once
// Johnson-Cook strength (13)-(14) and fracture strain (16), as plain functions.
#include "solver/materials/material.h"

namespace whipple::solver {

// Homologous temperature T*, eq. (14), clamped to [0, 1].
double homologous_temperature(const JohnsonCookStrengthParams& p, double temperature);

// Yield stress σ_y(ε̄p, ε̇̄, T), eq. (13). The rate term uses ε̇* = ε̇/ε̇0
// floored at 1 (docs/assumptions.md), so quasi-static loading never softens the material.
double johnson_cook_yield(const JohnsonCookStrengthParams& p, double plastic_strain,
                          double strain_rate, double temperature);

// Effective fracture strain ε_f, eq. (16), with σ* = −P/σ̄ (σ⁰ = −P). The rate
// term is floored as in the strength model; ε_f is floored at a tiny positive
// value so the damage increment Δε̄/ε_f stays finite.
double johnson_cook_fracture_strain(const JohnsonCookDamageParams& d,
                                    const JohnsonCookStrengthParams& p, double pressure,
                                    double effective_stress, double strain_rate,
                                    double temperature);

}  // namespace whipple::solver
