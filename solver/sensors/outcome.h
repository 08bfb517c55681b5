#pragma once
// Perforation outcome of a rear wall in the NASA convention (docs/walls.md "Outcome"):
//   P  — perforated: material leaves the rear face through a hole;
//   SP — detached spall: rear-face material leaves, but there is no hole;
//   NP — neither.
//
// The classifier works on one particle state (normally the end of the run):
//  1. Loose wall material: particles that carry no tension any more — Johnson-
//     Cook failure (D = 1), melting, composite fibre failure, and matrix
//     failure of a 90° ply (its in-plane stiffness is the matrix's).
//  2. Pieces: intact wall particles closer than bond_factor × their mean
//     lattice spacing are connected (union-find on a cell grid). A piece that
//     holds a particle whose initial position lies in the outer part of the
//     wall (|x0 − x_impact| ≥ anchor_fraction × W_r/2) is the wall itself
//     ("anchored"); every other piece, and every loose particle, is detached.
//  3. Hole: a raster over the wall's window is blocked wherever an anchored
//     intact particle lies within occupancy_factor × its spacing; a hole is a
//     4-connected path of open cells from above the wall to below it. Failed
//     or absent material is open, so this is the "through-thickness path of
//     failed material" of docs/walls.md, and a bulge that is still intact blocks it.
//  4. Ejecta: detached wall particles and non-wall particles inside the wall's
//     span, more than exit_distance below the rear face, moving away from it
//     faster than ejecta_speed.
//  P = hole and at least ejecta_min_particles ejecta; SP = no hole and at
//  least ejecta_min_particles detached wall ejecta; NP otherwise.
#include <string>

#include "solver/model.h"
#include "solver/particles.h"

namespace whipple::solver {

enum class Outcome { NP, SP, P };
const char* to_string(Outcome o);

// The wall as built (reference configuration).
struct WallGeometry {
  double x0 = -0.2, x1 = 0.2;   // m, free edges
  double y_top = 0;             // m, the face the debris reaches first
  double y_rear = -0.016;       // m, the rear face
  double x_impact = 0;          // m, the shot line
  // Axisymmetric (docs/axisymmetry.md): x is the radius, the wall the disc
  // [x0 = 0, x1 = R] about the shot line x_impact = 0, so its half width is
  // R and the axis closes the hole search; masses are per radian.
  bool rings = false;
  double half_width() const { return rings ? x1 - x0 : 0.5 * (x1 - x0); }
};

struct OutcomeSettings {
  double bond_factor = 2.0;         // connectivity radius / mean lattice spacing of the pair
  double occupancy_factor = 1.0;    // blocking radius of an anchored particle / its spacing
  double anchor_fraction = 0.5;     // outer part of the wall that anchors a piece
  double window_fraction = 0.9;     // part of the wall width searched for a hole
  double exit_distance = 0;         // m below the rear face; 0 = one wall spacing
  double ejecta_speed = 20.0;       // m/s, the least speed away from the rear face
  int ejecta_min_particles = 3;     // fewer ejecta than this are noise
};

struct OutcomeReport {
  Outcome outcome = Outcome::NP;
  bool hole = false;
  double hole_x = 0;                 // m, where the path leaves the bottom of the raster
  int wall_ejecta = 0;               // detached wall particles beyond the rear face, moving away
  int debris_ejecta = 0;             // projectile / shield particles beyond the rear face
  double wall_ejecta_mass = 0;       // kg/m
  double debris_ejecta_mass = 0;     // kg/m
  int loose_wall_particles = 0;      // failed wall particles
  int detached_wall_particles = 0;   // loose or in an unanchored piece
  int pieces = 0;                    // connected intact pieces of the wall
};

// Throws std::invalid_argument on a state with no wall particle.
OutcomeReport classify_outcome(const ParticleSet& ps, const Model& model, const WallGeometry& wall,
                               const OutcomeSettings& settings = {});

// Lattice spacing of particle i in its reference state, sqrt(m′/ρ0) (rings:
// sqrt(m′/(ρ0 r0)), m′ per radian).
double reference_spacing(const ParticleSet& ps, const Model& model, std::size_t i, bool rings = false);

// True for wall material that carries no tension any more (step 1 above).
bool is_loose(const ParticleSet& ps, const Model& model, std::size_t i);

}  // namespace whipple::solver
