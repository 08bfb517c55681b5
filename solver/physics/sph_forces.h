#pragma once
// The pair loop: continuity (1), momentum (2) and energy (3) with the
// artificial viscosity (4)-(6), and the SPH velocity gradient from which the
// strain-rate (9) and rotation-rate (10) tensors follow, over the
// cell-sorted particles. Each pair is evaluated once and adds to both
// particles (one block of the cell order per thread, no atomics; a run is
// reproducible for a given thread count, docs/performance.md "One visit per
// pair"). Axisymmetric, each particle then gathers its own terms against the
// mirror images across the axis and adds its ring terms.
#include <cstdint>
#include <vector>

#include "solver/neighbor_grid.h"
#include "solver/particles.h"
#include "solver/physics/sph_settings.h"

namespace whipple::solver {

struct Derivatives {
  std::vector<double> drho, dvx, dvy, de;
  // Velocity gradient L^{αβ} = ∂u^α/∂x^β from the pairs of one continuum.
  std::vector<double> Lxx, Lxy, Lyx, Lyy;
  // Hoop strain rate ε̇_θθ = u_r / r (axisymmetric; zero in plane strain).
  std::vector<double> Ltt;
  void resize(std::size_t n);
};

// What a neighbour contributes, packed in cell order so that the inner loop
// streams one contiguous array. Axisymmetric: mass per radian, and the
// entries marked † are divided by r (the area density η = ρ r replaces ρ,
// docs/axisymmetry.md).
struct PackedParticle {
  double x, y, vx, vy;
  double mass, volume;           // m, m/ρ (area m/η †)
  double sxx, syy, sxy;          // σ/ρ² (full stress, Pa·m⁶/kg²) †
  double pc;                     // max(P, 0)/ρ², for contact and failed pairs †
  double c, h, rho;
  std::int32_t group;            // contact group (layer)
  std::int32_t flags;            // kPackedBroken | kPackedInactive
};
// PackedParticle::flags: failed or melted (compression only); sleeping
// (kInactive: keeps zero rates, counts in its neighbours' sums).
constexpr std::int32_t kPackedBroken = 1, kPackedInactive = 2;

// One particle's pair sums in the one-visit loop: Σ V_j (u_i − u_j)·(x_i − x_j) F
// (× ρ_i gives ρ̇), u̇, ė and the velocity gradient L.
struct alignas(64) PairSums {  // one cache line
  double drho = 0, ax = 0, ay = 0, de = 0;
  double lxx = 0, lxy = 0, lyx = 0, lyy = 0;
  PairSums& operator+=(const PairSums& o) {
    drho += o.drho; ax += o.ax; ay += o.ay; de += o.de;
    lxx += o.lxx; lxy += o.lxy; lyx += o.lyx; lyy += o.lyy;
    return *this;
  }
};
// Axisymmetric: also N = Σ V_j (x_j − x_i) ∂W/∂x_j over the pairs that act,
// the kernel's radial normalisation that the ring terms use.
struct AxiPairSums : PairSums {
  double nxx = 0;
  AxiPairSums& operator+=(const AxiPairSums& o) {
    PairSums::operator+=(o);
    nxx += o.nxx;
    return *this;
  }
};
// One pair's terms for a particle in another thread's block.
template <class Sums>
struct PairSpill {
  std::size_t k;  // cell-order index
  Sums sums;
};
// The pair loop's working memory, kept between evaluations: the sums in
// cell order, each thread's block [block_start[t], block_start[t + 1]), and
// spills[t × team + u], thread t's terms for block u.
template <class Sums>
struct PairScratch {
  std::vector<Sums> sums;
  std::vector<std::size_t> block_start;
  std::vector<std::vector<PairSpill<Sums>>> spills;
};

// Monaghan's artificial stress R/ρ² of one particle (ArtificialStressSettings),
// in cell order beside PackedParticle, filled only when it is on, so that
// the pair loop streams no more data without it. †
struct ArtificialStress { double xx, yy, xy; };

class PairForces {
 public:
  struct SwitchState { double x, y, vx, vy; };

  // Evaluates the rates of ρ, u, e and the velocity gradient for every
  // particle. Requires ps.p and ps.c to hold the current EOS state and the
  // grid to be built on the current positions.
  //
  // Whether a contact pair is approaching is decided on `switch_state`
  // (x, y, vx, vy at the start of the time step; the current state if null),
  // so the contact force is one smooth function through all four RK4 stages:
  // a switch that flips between stages costs RK4 its order and shows up as
  // an energy error of ~0.3% in a 4 km/s impact, against ~1e-6 without.
  //
  // Axisymmetric (docs/axisymmetry.md): each particle also meets the mirror
  // images of its neighbours across the axis x = 0, and the hoop terms are
  // added per particle.
  //
  // With stress_fix.epsilon > 0 each continuum pair also carries Monaghan's
  // artificial stress (ArtificialStressSettings).
  void evaluate(const ParticleSet& ps, const NeighborGrid& grid, const InteractionTable& table,
                const ViscositySettings& visc, const ArtificialStressSettings& stress_fix,
                Derivatives& out, const std::vector<double>* switch_state = nullptr,
                Symmetry symmetry = Symmetry::PlaneStrain);

  // Pair interactions (within 2h) counted in the last evaluate().
  std::uint64_t last_pair_count() const { return pairs_; }

 private:
  std::vector<PackedParticle> packed_;
  std::vector<SwitchState> switch_;  // cell order, read only by contact pairs
  std::vector<ArtificialStress> stress_fix_;  // cell order, when ε > 0
  PairScratch<PairSums> plane_;
  PairScratch<AxiPairSums> axisymmetric_;
  std::uint64_t pairs_ = 0;
};

}  // namespace whipple::solver
