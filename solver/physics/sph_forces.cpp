#include "solver/physics/sph_forces.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>

#include <omp.h>

#include "solver/kernel.h"

namespace whipple::solver {

void Derivatives::resize(std::size_t n) {
  for (auto* v : {&drho, &dvx, &dvy, &de, &Lxx, &Lxy, &Lyx, &Lyy, &Ltt}) v->resize(n);
  // Zeroed in parallel, so the second thread does not wait on a serial fill
  // of nine arrays every evaluation.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    drho[i] = dvx[i] = dvy[i] = de[i] = Lxx[i] = Lxy[i] = Lyx[i] = Lyy[i] = Ltt[i] = 0.0;
}

namespace {

// Monaghan's artificial viscosity Π_ij, eqs. (4)-(6), of a pair with
// (u_i − u_j)·(x_i − x_j) = vdotx; zero for a receding pair.
inline double artificial_viscosity(const PackedParticle& pi, const PackedParticle& pj, double hij, double r2,
                                   double vdotx, const ViscositySettings& visc) {
  if (!(vdotx < 0.0)) return 0.0;
  const double mu = hij * vdotx / (r2 + visc.zeta * hij * hij);
  const double cbar = 0.5 * (pi.c + pj.c);
  const double rhobar = 0.5 * (pi.rho + pj.rho);
  return (-visc.a * mu * cbar + visc.b * mu * mu) / rhobar;
}

// The terms of one pair inside the kernel support, seen from i (the real
// pair loop and the axisymmetric image pass share them).
struct PairTerms {
  double F;          // ∇_i W_ij = F (x_i − x_j) = −∇_j W_ij
  double gx, gy;     // ∇_i W_ij
  double dvx, dvy;   // u_i − u_j
  double vdotx;      // (u_i − u_j)·(x_i − x_j), the same seen from j
  double bx, by;     // (σ_i/ρ_i² + σ_j/ρ_j² − Π δ) · ∇_i W, eq. (2): i gets m_j ×, j gets −m_i ×
  double fn;         // f⁴ of the artificial stress (0 without it)
  bool gradient;     // a continuum pair: it enters the velocity gradient
};

// The terms of the pair (i, j) at separation (dx, dy), r2 = dx² + dy², inside
// the support of h_ij. pj is j as i sees it; Mirror: it is the mirror image
// across the axis of the particle at kj, whose switch state and artificial
// stress are read here and mirrored too (x, u_x and the xy parts change
// sign). Axi: the viscosity is over the pair's mean area density η̄ = ρ̄ r̄.
// Returns false for a contact pair that recedes, which has no terms.
// (Inlined by force: called per pair, a call would cost 25 %.)
template <bool Fix, bool Axi, bool Mirror, class NearestX>
[[gnu::always_inline]] inline bool pair_terms(const PackedParticle& pi, const PackedParticle& pj, std::uint32_t kj,
                                              double dx, double dy, double r2, double hij, bool continuum,
                                              const PairForces::SwitchState& si, const PairForces::SwitchState* sw,
                                              const ArtificialStress& ri, const ArtificialStress* stress_fix,
                                              const ViscositySettings& visc, double as_w0, NearestX nearest_x,
                                              PairTerms& t) {
  const double r = std::sqrt(r2);
  t.F = kernel::gradient_factor(r, hij);
  t.gx = t.F * dx; t.gy = t.F * dy;
  t.dvx = pi.vx - pj.vx; t.dvy = pi.vy - pj.vy;
  t.vdotx = t.dvx * dx + t.dvy * dy;

  double pi_visc = artificial_viscosity(pi, pj, hij, r2, t.vdotx, visc);
  if constexpr (Axi)
    if (pi_visc != 0.0) pi_visc /= std::max(0.5 * (std::abs(pi.x) + std::abs(pj.x)), kAxisRadiusFloor * hij);

  t.fn = 0.0;
  if (continuum && !((pi.flags | pj.flags) & kPackedBroken)) {
    double axx = pi.sxx + pj.sxx - pi_visc;
    double ayy = pi.syy + pj.syy - pi_visc;
    double axy = pi.sxy + pj.sxy;
    if constexpr (Fix) {  // the artificial stress, f⁴ (R_i + R_j)
      ArtificialStress rj = stress_fix[kj];
      if constexpr (Mirror) rj.xy = -rj.xy;
      const double f = kernel::W(r, hij) * hij * hij * as_w0;
      const double f2 = f * f;
      t.fn = f2 * f2;
      axx += (ri.xx + rj.xx) * t.fn;
      ayy += (ri.yy + rj.yy) * t.fn;
      axy += (ri.xy + rj.xy) * t.fn;
    }
    t.bx = axx * t.gx + axy * t.gy;
    t.by = axy * t.gx + ayy * t.gy;
    t.gradient = true;
    return true;
  }
  // Contact (Figure 2), or material that has failed: positive pressure
  // only. Separate bodies interact only while approaching; failed material
  // of one body pushes whenever it is compressed.
  if (!continuum) {
    const PairForces::SwitchState& sj = sw[kj];
    const double sdx = Mirror ? si.x + sj.x : nearest_x(si.x - sj.x);  // x_i − (−x_j) for the image
    const double sdvx = Mirror ? si.vx + sj.vx : si.vx - sj.vx;
    if (sdvx * sdx + (si.vy - sj.vy) * (si.y - sj.y) >= 0.0) return false;
  }
  const double a = -(pi.pc + pj.pc) - pi_visc;
  t.bx = a * t.gx;
  t.by = a * t.gy;
  t.gradient = false;
  return true;
}

// Adds the pair's terms for i, with j's mass and volume, to i's sums.
template <bool Axi, class Sums>
[[gnu::always_inline]] inline void add_i_terms(Sums& s, const PackedParticle& pj, const PairTerms& t, double dx) {
  const double tx = pj.mass * t.bx, ty = pj.mass * t.by;
  s.ax += tx; s.ay += ty;
  s.drho += pj.volume * t.vdotx * t.F;            // eq. (1)
  s.de -= 0.5 * (t.dvx * tx + t.dvy * ty);        // eq. (3)
  if constexpr (Axi) s.nxx -= pj.volume * dx * t.gx;
  if (t.gradient) {  // L^{αβ} = Σ V_j (u_j − u_i)^α ∂_β W, eqs. (9)-(10)
    s.lxx -= pj.volume * t.dvx * t.gx; s.lxy -= pj.volume * t.dvx * t.gy;
    s.lyx -= pj.volume * t.dvy * t.gx; s.lyy -= pj.volume * t.dvy * t.gy;
  }
}

// A fresh entry of thread t's spill list for the block that holds
// cell-order index kj (beyond t's own block); out of line, the rare path.
template <class Sums>
[[gnu::noinline]] Sums& spill_slot(std::vector<std::vector<PairSpill<Sums>>>& spills,
                                   const std::vector<std::size_t>& start, int t, int team, std::size_t kj) {
  const int block = static_cast<int>(std::upper_bound(start.begin(), start.end(), kj) - start.begin()) - 1;
  auto& list = spills[static_cast<std::size_t>(t) * team + block];
  list.push_back({kj, Sums{}});
  return list.back().sums;
}

// The axisymmetric terms of particle k (cell order) that no pair of real
// particles carries (docs/axisymmetry.md), added to its pair sums s: its own
// terms against the mirror images of its neighbours across the axis (x, u_x
// and σ_xy change sign; i's own image included), then its ring terms.
// Returns the image pairs that act.
template <bool Fix>
std::uint64_t axisymmetric_particle_terms(const ParticleSet& ps, const NeighborGrid& grid, std::size_t k,
                                          const std::vector<PackedParticle>& packed,
                                          const std::vector<PairForces::SwitchState>& sw,
                                          const InteractionTable& table, const ViscositySettings& visc,
                                          const ArtificialStress* stress_fix, double as_w0, AxiPairSums& s,
                                          double& hoop_rate) {
  const PackedParticle& pi = packed[k];
  const std::uint32_t i = grid.order()[k];
  const std::uint8_t* bonded_row = table.bonded.data() + static_cast<std::size_t>(pi.group) * table.groups;
  const PairForces::SwitchState& si = sw[k];
  static constexpr ArtificialStress kNone{0.0, 0.0, 0.0};
  const ArtificialStress& ri = Fix ? stress_fix[k] : kNone;
  double own_mirror_x = 0;  // the x part of i's own stress term against the images
  std::uint64_t image_pairs = 0;

  grid.for_each_candidate_range(-pi.x, pi.y, pi.h, [&](std::uint32_t begin, std::uint32_t end) {
    for (std::uint32_t kj = begin; kj < end; ++kj) {
      PackedParticle pj = packed[kj];
      pj.x = -pj.x; pj.vx = -pj.vx; pj.sxy = -pj.sxy;
      const double dx = pi.x - pj.x;
      const double dy = pi.y - pj.y;
      const double r2 = dx * dx + dy * dy;
      const double hij = 0.5 * (pi.h + pj.h);
      if (r2 >= 4.0 * hij * hij || r2 <= 1e-24 * hij * hij) continue;  // outside support, or on the axis
      ++image_pairs;
      PairTerms t;
      if (!pair_terms<Fix, true, true>(pi, pj, kj, dx, dy, r2, hij, bonded_row[pj.group] != 0, si, sw.data(), ri,
                                       stress_fix, visc, as_w0, [](double d) { return d; }, t))
        continue;
      add_i_terms<true>(s, pj, t, dx);
      if (t.gradient) own_mirror_x += pj.mass * ((pi.sxx + ri.xx * t.fn) * t.gx + (pi.sxy + ri.xy * t.fn) * t.gy);
      else own_mirror_x -= pj.mass * pi.pc * t.gx;
    }
  });

  // Per ring:
  //  - the geometric term of the radial momentum, (σ_rr − σ_θθ)/(ρ r).
  //    The pair sums already hold N σ_rr/(ρ r) of it, through i's own
  //    term m_j σ_i/(ρ_i² r_i) · ∇W, with N = Σ V_j (x_j − x_i) ∂W/∂x_j
  //    the kernel's normalisation over the pairs that act (≈ 0.99 inside
  //    the lattice at h = 1.2 Δx, ≈ 0.5 at a free face). The ring adds
  //    the rest, ((1 − N) σ_rr − σ_θθ)/(ρ r): a compressed body at rest
  //    is in equilibrium to rounding (the bare hoop term −σ_θθ/(ρ r)
  //    leaves ~1 % of P/(ρ r), an axis jet), and the hoop stress of a
  //    free face acts in full;
  //  - the axis correction, −2 × the radial part of i's own term against
  //    the images, which turns it from the even into the odd
  //    continuation of η = ρ r across the axis;
  //  - ε̇_θθ = N u_r / r in continuity and the stress rate, with the
  //    same normalisation as the in-plane gradient (u_r ∝ r then has
  //    ε̇_θθ = ε̇_rr exactly).
  // The work of the ring's force enters e, so energy is conserved
  // exactly; it has no axial part, so the axial momentum is too.
  const double inv_r = 1.0 / std::max(pi.x, kAxisRadiusFloor * pi.h);
  const bool broken = ps.flags[i] & (kFailed | kMelted);
  const double sigma_rr = (broken ? 0.0 : ps.sxx[i]) - ps.p[i];
  const double sigma_tt = ps.szz[i] - ps.p[i];
  const double a_ring = ((1.0 - s.nxx) * sigma_rr - sigma_tt) * inv_r / pi.rho - 2.0 * own_mirror_x;
  s.ax += a_ring;
  s.de -= pi.vx * a_ring;
  hoop_rate = s.nxx * pi.vx * inv_r;
  s.drho -= hoop_rate;
  return image_pairs;
}

// The pair loop visits each pair once, from the first of the two in cell
// order, and adds its terms to both: the pair's bracket of eq. (2), its
// kernel gradient and its viscosity are the same seen from either side (∇_j W
// = −∇_i W), so half the work of a gather. Each thread takes one contiguous
// block of the cell order (the blocks of equal weight, below) and adds the
// second particle's terms straight into the shared sums where that particle
// is in its own block; for one beyond it (the next rows of cells, another
// grid level) the terms go to the thread's spill list for that block, which
// the block's own thread adds after the loop, in thread order. So there are
// no atomics, memory beyond the sums grows with the block boundaries, not
// with the thread count, and a run is reproducible for a given thread count
// (the order of the sums, hence the rounding, depends on it).
// Axisymmetric (Axi; never periodic), a real pair's terms are the plane
// pair's with η = ρ r for ρ (PackedParticle †) and the viscosity over the
// pair's mean radius, both symmetric in i and j; the images and the ring
// terms are then added per particle (axisymmetric_particle_terms).
template <bool Periodic, bool Fix, bool Axi>
std::uint64_t pair_loop(const ParticleSet& ps, const NeighborGrid& grid, const std::vector<PackedParticle>& packed,
                        const std::vector<PairForces::SwitchState>& sw, const InteractionTable& table,
                        const ViscositySettings& visc, Derivatives& out, const ArtificialStress* stress_fix,
                        double as_w0, bool any_sleeping,
                        PairScratch<std::conditional_t<Axi, AxiPairSums, PairSums>>& scratch) {
  static_assert(!(Periodic && Axi), "x is the radius");
  using Sums = std::conditional_t<Axi, AxiPairSums, PairSums>;
  const auto& order = grid.order();
  const std::size_t n = order.size();
  const double period = grid.period();
  const double half_period = 0.5 * period;
  // The x separation to the nearest periodic image (periodic x only).
  auto nearest_x = [&](double d) {
    if constexpr (Periodic) {
      if (d > half_period) d -= period;
      else if (d < -half_period) d += period;
    }
    return d;
  };
  const std::uint8_t* bonded = table.bonded.data();
  const int ngroups = table.groups;
  std::uint64_t pair_count = 0;
  std::vector<Sums>& acc = scratch.sums;
  acc.resize(n);
  std::vector<std::size_t>& start = scratch.block_start;
  std::vector<std::vector<PairSpill<Sums>>>& spills = scratch.spills;

#pragma omp parallel reduction(+ : pair_count)
  {
    const int team = omp_get_num_threads();
    const int t = omp_get_thread_num();
#pragma omp single
    {
      // Blocks of equal weight: a particle awake counts 1, a sleeping one
      // (which visits nothing) none.
      start.assign(static_cast<std::size_t>(team) + 1, n);
      start[0] = 0;
      if (team > 1) {
        auto weight = [&](std::size_t k) { return (packed[k].flags & kPackedInactive) ? 0.0 : 1.0; };
        double total = 0;
        for (std::size_t k = 0; k < n; ++k) total += weight(k);
        double run = 0;
        int next = 1;
        for (std::size_t k = 0; k < n && next < team; ++k) {
          run += weight(k);
          while (next < team && run >= total * next / team) start[next++] = k + 1;
        }
      }
      spills.resize(static_cast<std::size_t>(team) * team);
    }
    const std::size_t lo = start[t], hi = start[t + 1];
    // Local pointers: the out-of-line spill_slot cannot change them, so the
    // loop need not reload them after each pair.
    Sums* const sums = acc.data();
    std::fill(acc.begin() + lo, acc.begin() + hi, Sums{});
    for (int u = 0; u < team; ++u) spills[static_cast<std::size_t>(t) * team + u].clear();
    const PackedParticle* const pk = packed.data();
    const PairForces::SwitchState* const swp = sw.data();
    // The block's pairs; with one thread nothing spills, and the loop is
    // compiled without the out-of-line call (which costs a single-thread
    // evaluation 3.5 %: the registers it would clobber).
    auto block = [&](auto spill_tag) {
      constexpr bool kSpill = decltype(spill_tag)::value;
      for (std::size_t k = lo; k < hi; ++k) {
        // Copies, not references, of i's data: locals that spill_slot cannot
        // reach stay in registers across the pairs.
        const PackedParticle pi = pk[k];
        // A sleeping (kInactive) particle keeps zero rates: it is at rest and
        // unstressed, and its waker (solver/cases/paper_setup.h) activates it
        // before any moving particle comes within a kernel support
        // (docs/walls.md). It visits nothing: its pairs with awake particles
        // are visited from their side, whichever comes first.
        if (pi.flags & kPackedInactive) continue;
        const std::uint8_t* bonded_row = bonded + static_cast<std::size_t>(pi.group) * ngroups;
        const PairForces::SwitchState si = sw[k];
        const ArtificialStress ri = Fix ? stress_fix[k] : ArtificialStress{0.0, 0.0, 0.0};
        Sums own{};
        std::uint64_t local_pairs = 0;

        // One pair; j_side: j is awake and after i, so it gets its terms here.
        // (Inlined by force: called from two loops, it would otherwise be a
        // call per pair, 25 % slower.)
        auto visit = [&](std::uint32_t kj, bool j_side) __attribute__((always_inline)) {
          const PackedParticle& pj = pk[kj];
          const double dx = nearest_x(pi.x - pj.x);
          const double dy = pi.y - pj.y;
          const double r2 = dx * dx + dy * dy;
          const double hij = 0.5 * (pi.h + pj.h);
          if (r2 >= 4.0 * hij * hij || r2 <= 1e-24 * hij * hij) return;  // outside support, or coincident
          local_pairs += 1 + static_cast<unsigned>(j_side);  // as the gather counts: per awake side
          PairTerms pt;
          if (!pair_terms<Fix, Axi, false>(pi, pj, kj, dx, dy, r2, hij, bonded_row[pj.group] != 0, si, swp, ri,
                                           stress_fix, visc, as_w0, nearest_x, pt))
            return;
          add_i_terms<Axi>(own, pj, pt, dx);
          if (j_side) {
            Sums* slot = sums + kj;
            if constexpr (kSpill) {
              if (kj >= hi) slot = &spill_slot(spills, start, t, team, kj);
            }
            Sums& o = *slot;
            const double tx = -pi.mass * pt.bx, ty = -pi.mass * pt.by;
            o.ax += tx; o.ay += ty;
            o.drho += pi.volume * pt.vdotx * pt.F;
            o.de += 0.5 * (pt.dvx * tx + pt.dvy * ty);      // u_j − u_i = −(u_i − u_j)
            if constexpr (Axi) o.nxx -= pi.volume * dx * pt.gx;  // (x_i − x_j)(∇_j W)_x = (x_j − x_i)(∇_i W)_x
            if (pt.gradient) {  // (u_i − u_j)^α (∇_j W)^β = (u_i − u_j)^α (−∇_i W)^β
              o.lxx -= pi.volume * pt.dvx * pt.gx; o.lxy -= pi.volume * pt.dvx * pt.gy;
              o.lyx -= pi.volume * pt.dvy * pt.gx; o.lyy -= pi.volume * pt.dvy * pt.gy;
            }
          }
        };
        grid.for_each_candidate_range(pi.x, pi.y, pi.h, [&](std::uint32_t begin, std::uint32_t end) {
          const auto kk = static_cast<std::uint32_t>(k);
          // Before i: only sleeping neighbours (the awake ones visit i).
          if (any_sleeping)
            for (std::uint32_t kj = begin; kj < std::min(end, kk); ++kj)
              if (pk[kj].flags & kPackedInactive) visit(kj, false);
          // After i: every neighbour; the awake ones get their terms too.
          for (std::uint32_t kj = std::max(begin, kk + 1); kj < end; ++kj)
            visit(kj, !(pk[kj].flags & kPackedInactive));
        });
        acc[k] += own;
        pair_count += local_pairs;
      }
    };
    if (team > 1) block(std::true_type{});
    else block(std::false_type{});
#pragma omp barrier
    // The other threads' terms for this block, in thread order.
    for (int from = 0; from < t; ++from)
      for (const PairSpill<Sums>& sp : spills[static_cast<std::size_t>(from) * team + t]) acc[sp.k] += sp.sums;
    std::uint64_t image_pairs = 0;
    for (std::size_t k = lo; k < hi; ++k) {
      Sums& sum = acc[k];
      const std::uint32_t i = order[k];
      if constexpr (Axi) {
        double hoop_rate = 0.0;  // a sleeper's rates stay zero
        if (!(packed[k].flags & kPackedInactive))
          image_pairs += axisymmetric_particle_terms<Fix>(ps, grid, k, packed, sw, table, visc, stress_fix, as_w0,
                                                          sum, hoop_rate);
        out.Ltt[i] = hoop_rate;
      }
      out.drho[i] = packed[k].rho * sum.drho;
      out.dvx[i] = sum.ax; out.dvy[i] = sum.ay; out.de[i] = sum.de;
      out.Lxx[i] = sum.lxx; out.Lxy[i] = sum.lxy; out.Lyx[i] = sum.lyx; out.Lyy[i] = sum.lyy;
    }
    pair_count += image_pairs;
  }
  return pair_count;
}

}  // namespace

void PairForces::evaluate(const ParticleSet& ps, const NeighborGrid& grid,
                          const InteractionTable& table, const ViscositySettings& visc,
                          const ArtificialStressSettings& stress_fix, Derivatives& out,
                          const std::vector<double>* switch_state, Symmetry symmetry) {
  const bool axi = symmetry == Symmetry::Axisymmetric;
  const double as_eps = stress_fix.epsilon;
  // f = W(r, h) / W(Δp, h) = h² W(r, h) × as_w0, the kernel's shape being h-free.
  const double as_w0 = as_eps > 0.0 ? 1.0 / kernel::W(1.0 / stress_fix.h_over_dx, 1.0) : 0.0;
  if (axi && grid.periodic_x())
    throw std::invalid_argument("an axisymmetric model cannot be periodic in x (x is the radius)");
  const auto& order = grid.order();
  const std::size_t n = order.size();
  packed_.resize(n);
  switch_.resize(n);
  if (as_eps > 0.0) stress_fix_.resize(n);
  out.resize(ps.size());
  const double* sx = switch_state ? switch_state[0].data() : ps.x.data();
  const double* sy = switch_state ? switch_state[1].data() : ps.y.data();
  const double* svx = switch_state ? switch_state[2].data() : ps.vx.data();
  const double* svy = switch_state ? switch_state[3].data() : ps.vy.data();
  bool any_sleeping = false;  // the plane loop then looks for sleeping neighbours before i too
#pragma omp parallel for schedule(static) reduction(|| : any_sleeping)
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = order[k];
    const double rho = ps.rho[i];
    double inv_r2 = 1.0 / (rho * rho);
    const double p = ps.p[i];
    PackedParticle& q = packed_[k];
    q.x = ps.x[i]; q.y = ps.y[i]; q.vx = ps.vx[i]; q.vy = ps.vy[i];
    q.mass = ps.mass[i]; q.volume = ps.mass[i] / rho;
    if (axi) {  // η = ρ r in place of ρ in the volume and the stress terms
      const double inv_r = 1.0 / std::max(ps.x[i], kAxisRadiusFloor * ps.h[i]);
      q.volume *= inv_r;
      inv_r2 *= inv_r;
    }
    q.sxx = (ps.sxx[i] - p) * inv_r2;   // σ = s − P δ, eq. (7)
    q.syy = (ps.syy[i] - p) * inv_r2;
    q.sxy = ps.sxy[i] * inv_r2;
    q.pc = (p > 0 ? p : 0.0) * inv_r2;
    if (as_eps > 0.0) {
      ArtificialStress& rq = stress_fix_[k];
      rq = {0.0, 0.0, 0.0};
      if (!(ps.flags[i] & (kFailed | kMelted))) {
        // R = −ε σ' in the principal frame of the in-plane stress, for its
        // tensile principal values σ' > 0 only, rotated back; from σ/ρ² (and
        // /r in the axisymmetric mode), so R carries the same scaling. The
        // hoop stress has no pair term and so no artificial stress.
        const double a = q.sxx, b = q.syy, c = q.sxy;
        const double mean = 0.5 * (a + b), rad = std::sqrt(0.25 * (a - b) * (a - b) + c * c);
        const double s1 = mean + rad, s2 = mean - rad;
        const double th = 0.5 * std::atan2(2.0 * c, a - b);
        const double cs = std::cos(th), sn = std::sin(th);
        const double r1 = s1 > 0 ? -as_eps * s1 : 0.0, r2 = s2 > 0 ? -as_eps * s2 : 0.0;
        rq.xx = r1 * cs * cs + r2 * sn * sn;
        rq.yy = r1 * sn * sn + r2 * cs * cs;
        rq.xy = (r1 - r2) * cs * sn;
      }
    }
    q.c = ps.c[i]; q.h = ps.h[i]; q.rho = rho;
    q.group = ps.layer[i];
    q.flags = ((ps.flags[i] & (kFailed | kMelted)) ? kPackedBroken : 0) |
               ((ps.flags[i] & kInactive) ? kPackedInactive : 0);
    any_sleeping = any_sleeping || (ps.flags[i] & kInactive);
    switch_[k] = {sx[i], sy[i], svx[i], svy[i]};
  }
  const ArtificialStress* rfix = as_eps > 0.0 ? stress_fix_.data() : nullptr;
  // The artificial stress is a template switch, so that without it the pair
  // loop is the same code as before it existed.
  auto plane = [&](auto periodic, auto fix) {
    return pair_loop<decltype(periodic)::value, decltype(fix)::value, false>(
        ps, grid, packed_, switch_, table, visc, out, rfix, as_w0, any_sleeping, plane_);
  };
  auto axisymmetric = [&](auto fix) {
    return pair_loop<false, decltype(fix)::value, true>(ps, grid, packed_, switch_, table, visc, out, rfix, as_w0,
                                                        any_sleeping, axisymmetric_);
  };
  using T = std::true_type;
  using F = std::false_type;
  if (axi) pairs_ = rfix ? axisymmetric(T{}) : axisymmetric(F{});
  else if (grid.periodic_x()) pairs_ = rfix ? plane(T{}, T{}) : plane(T{}, F{});
  else pairs_ = rfix ? plane(F{}, T{}) : plane(F{}, F{});
}

}  // namespace whipple::solver
