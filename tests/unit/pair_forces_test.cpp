// The plane pair loop (PairForces::evaluate, docs/performance.md "One visit
// per pair") against a direct O(n²) gather of eqs. (1)-(6) and (9)-(10): a
// jittered block of two contact groups, smoothing lengths over two grid
// levels, failed particles, sleeping ones and random velocities and
// stresses. Each particle's rates must be the gather's to rounding, on 1 to
// 4 threads (each thread's block spilling terms into the others'); a
// sleeping particle keeps zero rates; and without
// sleepers the pair terms conserve momentum and energy exactly (each pair's
// force on j is minus its force on i), so Σ m u̇ and Σ m (ė + u·u̇) vanish
// to rounding. The axisymmetric loop (each real pair once, then each
// particle's mirror images and ring terms, docs/axisymmetry.md) is held to a
// direct O(n²) gather of the same equations in the same way.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "solver/kernel.h"
#include "solver/neighbor_grid.h"
#include "solver/particles.h"
#include "solver/physics/sph_forces.h"
#include "solver/physics/sph_settings.h"

namespace solver = whipple::solver;
namespace kernel = whipple::solver::kernel;

namespace {

constexpr double kDx = 1e-3;     // lattice spacing, m
constexpr int kCols = 30, kRows = 24;
constexpr double kPeriod = kCols * kDx;

struct Block {
  solver::ParticleSet ps;
  solver::InteractionTable table;
};

// Rows 0-11 are group 0, rows 12-23 group 1 (not bonded: contact pairs
// across y = 12 mm); group 2, bonded to 0, is every fifth particle of the
// lower half. h is 1.2 Δx, and 2.0-2.6 Δx in a patch (a second grid level).
Block make_block(bool with_sleepers, unsigned seed) {
  Block b;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto& ps = b.ps;
  ps.resize(kCols * kRows);
  for (int r = 0; r < kRows; ++r)
    for (int c = 0; c < kCols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * kCols + c;
      ps.x[i] = (c + 0.5 + 0.15 * u(rng)) * kDx;
      ps.y[i] = (r + 0.5 + 0.15 * u(rng)) * kDx;
      ps.vx[i] = 300.0 * u(rng);
      ps.vy[i] = 300.0 * u(rng);
      ps.rho[i] = 2700.0 * (1.0 + 0.05 * u(rng));
      ps.mass[i] = 2700.0 * kDx * kDx * (1.0 + 0.05 * u(rng));
      const bool patch = c >= 10 && c < 16 && r >= 8 && r < 14;
      ps.h[i] = (patch ? 2.3 + 0.3 * u(rng) : 1.2 + 0.05 * u(rng)) * kDx;
      ps.p[i] = 2e9 * u(rng);  // tension too: the contact rule keeps only P > 0
      ps.c[i] = 5000.0 * (1.0 + 0.1 * u(rng));
      ps.sxx[i] = 3e8 * u(rng);
      ps.syy[i] = 3e8 * u(rng);
      ps.sxy[i] = 2e8 * u(rng);
      ps.layer[i] = r < kRows / 2 ? (i % 5 == 0 ? 2 : 0) : 1;
      if (i % 7 == 3) ps.flags[i] |= solver::kFailed;
      if (i % 11 == 5) ps.flags[i] |= solver::kMelted;
      if (with_sleepers && r < 3 && c % 3 == 0) ps.flags[i] |= solver::kInactive;
    }
  b.table.resize(3);
  b.table.bond(0, 2);
  return b;
}

struct Rates {
  std::vector<double> drho, dvx, dvy, de, Lxx, Lxy, Lyx, Lyy, Ltt;
  std::uint64_t pairs = 0;
};

// R/ρ² of Monaghan's artificial stress (sph_settings.h): −ε times the
// tensile principal values of σ/ρ², rotated back; none for broken material.
std::array<double, 3> artificial_stress(const solver::ParticleSet& ps, std::size_t i, double eps) {
  if (eps <= 0 || (ps.flags[i] & (solver::kFailed | solver::kMelted))) return {0, 0, 0};
  const double ir2 = 1.0 / (ps.rho[i] * ps.rho[i]);
  const double a = (ps.sxx[i] - ps.p[i]) * ir2, b = (ps.syy[i] - ps.p[i]) * ir2, c = ps.sxy[i] * ir2;
  const double mean = 0.5 * (a + b), rad = std::sqrt(0.25 * (a - b) * (a - b) + c * c);
  const double th = 0.5 * std::atan2(2.0 * c, a - b);
  const double cs = std::cos(th), sn = std::sin(th);
  const double r1 = mean + rad > 0 ? -eps * (mean + rad) : 0.0, r2 = mean - rad > 0 ? -eps * (mean - rad) : 0.0;
  return {r1 * cs * cs + r2 * sn * sn, r1 * sn * sn + r2 * cs * cs, (r1 - r2) * cs * sn};
}

// One pair's kinematics: i against a neighbour at x_i − dx, y_j moving
// (vx_j, vy_j); false outside the kernel's support.
struct PairKinematics {
  double dx, dy, r2, hij, r, F, gx, gy, dvx, dvy, vdotx;
};
bool pair_kinematics(const solver::ParticleSet& ps, std::size_t i, std::size_t j, double dx, double vx_j,
                     PairKinematics& k) {
  k.dx = dx;
  k.dy = ps.y[i] - ps.y[j];
  k.r2 = k.dx * k.dx + k.dy * k.dy;
  k.hij = 0.5 * (ps.h[i] + ps.h[j]);
  if (k.r2 >= 4 * k.hij * k.hij) return false;
  k.r = std::sqrt(k.r2);
  k.F = kernel::dW(k.r, k.hij) / k.r;
  k.gx = k.F * k.dx;
  k.gy = k.F * k.dy;
  k.dvx = ps.vx[i] - vx_j;
  k.dvy = ps.vy[i] - ps.vy[j];
  k.vdotx = k.dvx * k.dx + k.dvy * k.dy;
  return true;
}

// Eqs. (1)-(6), (9)-(10) summed over every j for every active i.
Rates direct_gather(const Block& b, bool periodic, double as_eps) {
  const auto& ps = b.ps;
  const solver::ViscositySettings visc;
  const std::size_t n = ps.size();
  const double w0 = as_eps > 0 ? 1.0 / kernel::W(1.0 / 1.2, 1.0) : 0.0;
  Rates out;
  for (auto* v : {&out.drho, &out.dvx, &out.dvy, &out.de, &out.Lxx, &out.Lxy, &out.Lyx, &out.Lyy}) v->assign(n, 0.0);
  auto wrap = [&](double d) { return periodic ? d - kPeriod * std::round(d / kPeriod) : d; };
  for (std::size_t i = 0; i < n; ++i) {
    if (ps.flags[i] & solver::kInactive) continue;
    const auto ri = artificial_stress(ps, i, as_eps);
    const bool broken_i = ps.flags[i] & (solver::kFailed | solver::kMelted);
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      PairKinematics k;
      if (!pair_kinematics(ps, i, j, wrap(ps.x[i] - ps.x[j]), ps.vx[j], k)) continue;
      ++out.pairs;
      const auto [dx, dy, r2, hij, r, F, gx, gy, dvx, dvy, vdotx] = k;
      double Pi = 0;
      if (vdotx < 0) {
        const double mu = hij * vdotx / (r2 + visc.zeta * hij * hij);
        Pi = (-visc.a * mu * 0.5 * (ps.c[i] + ps.c[j]) + visc.b * mu * mu) / (0.5 * (ps.rho[i] + ps.rho[j]));
      }
      const double ir2 = 1.0 / (ps.rho[i] * ps.rho[i]), jr2 = 1.0 / (ps.rho[j] * ps.rho[j]);
      const bool continuum = b.table.is_bonded(ps.layer[i], ps.layer[j]);
      const bool broken_j = ps.flags[j] & (solver::kFailed | solver::kMelted);
      const double Vj = ps.mass[j] / ps.rho[j];
      double tx, ty;
      if (continuum && !broken_i && !broken_j) {
        double axx = (ps.sxx[i] - ps.p[i]) * ir2 + (ps.sxx[j] - ps.p[j]) * jr2 - Pi;
        double ayy = (ps.syy[i] - ps.p[i]) * ir2 + (ps.syy[j] - ps.p[j]) * jr2 - Pi;
        double axy = ps.sxy[i] * ir2 + ps.sxy[j] * jr2;
        if (as_eps > 0) {
          const auto rj = artificial_stress(ps, j, as_eps);
          const double f = kernel::W(r, hij) * hij * hij * w0, f4 = f * f * f * f;
          axx += (ri[0] + rj[0]) * f4;
          ayy += (ri[1] + rj[1]) * f4;
          axy += (ri[2] + rj[2]) * f4;
        }
        tx = ps.mass[j] * (axx * gx + axy * gy);
        ty = ps.mass[j] * (axy * gx + ayy * gy);
        out.Lxx[i] -= Vj * dvx * gx; out.Lxy[i] -= Vj * dvx * gy;
        out.Lyx[i] -= Vj * dvy * gx; out.Lyy[i] -= Vj * dvy * gy;
      } else {
        if (!continuum && vdotx >= 0) continue;  // separating contact pair: no force
        const double a = -(std::max(ps.p[i], 0.0) * ir2 + std::max(ps.p[j], 0.0) * jr2) - Pi;
        tx = ps.mass[j] * a * gx;
        ty = ps.mass[j] * a * gy;
      }
      out.dvx[i] += tx; out.dvy[i] += ty;
      out.drho[i] += ps.rho[i] * Vj * vdotx * F;
      out.de[i] -= 0.5 * (dvx * tx + dvy * ty);
    }
  }
  return out;
}

// The axisymmetric equations (docs/axisymmetry.md) summed directly: x is
// the radius r, m the mass per radian, η = ρ r in place of ρ in the volumes,
// the stress terms and the viscosity's mean density; each active i meets
// every other particle and every particle's mirror image across the axis
// (x, u_x, σ_xy and the artificial stress's xy negated; its own included),
// and then gets its ring terms with N = Σ V_j (x_j − x_i) ∂W/∂x_j.
Rates direct_axisymmetric_gather(const Block& b, double as_eps) {
  const auto& ps = b.ps;
  const solver::ViscositySettings visc;
  const std::size_t n = ps.size();
  const double w0 = as_eps > 0 ? 1.0 / kernel::W(1.0 / 1.2, 1.0) : 0.0;
  const double floor = solver::kAxisRadiusFloor;
  Rates out;
  for (auto* v : {&out.drho, &out.dvx, &out.dvy, &out.de, &out.Lxx, &out.Lxy, &out.Lyx, &out.Lyy, &out.Ltt})
    v->assign(n, 0.0);
  auto radius = [&](std::size_t j) { return std::max(ps.x[j], floor * ps.h[j]); };
  auto broken = [&](std::size_t j) { return (ps.flags[j] & (solver::kFailed | solver::kMelted)) != 0; };
  for (std::size_t i = 0; i < n; ++i) {
    if (ps.flags[i] & solver::kInactive) continue;
    const double ri_ = radius(i);
    const double ei = 1.0 / (ps.rho[i] * ps.rho[i] * ri_);  // 1/(ρ² r)
    const auto Ri = artificial_stress(ps, i, as_eps);
    const std::array<double, 3> Ris = {Ri[0] / ri_, Ri[1] / ri_, Ri[2] / ri_};
    double nxx = 0, own_image_x = 0;
    for (int image = 0; image < 2; ++image)
      for (std::size_t j = 0; j < n; ++j) {
        if (!image && j == i) continue;
        const double sgn = image ? -1.0 : 1.0;  // the image: x, u_x, σ_xy and R_xy negated
        PairKinematics k;
        if (!pair_kinematics(ps, i, j, ps.x[i] - sgn * ps.x[j], sgn * ps.vx[j], k)) continue;
        ++out.pairs;
        const auto [dx, dy, r2, hij, r, F, gx, gy, dvx, dvy, vdotx] = k;
        double Pi = 0;
        if (vdotx < 0) {
          const double mu = hij * vdotx / (r2 + visc.zeta * hij * hij);
          const double mean_r = std::max(0.5 * (ps.x[i] + ps.x[j]), floor * hij);
          Pi = (-visc.a * mu * 0.5 * (ps.c[i] + ps.c[j]) + visc.b * mu * mu) / (0.5 * (ps.rho[i] + ps.rho[j])) /
               mean_r;
        }
        const double rj_ = radius(j);
        const double ej = 1.0 / (ps.rho[j] * ps.rho[j] * rj_);
        const double Vj = ps.mass[j] / (ps.rho[j] * rj_);
        const bool continuum = b.table.is_bonded(ps.layer[i], ps.layer[j]);
        double tx, ty;
        if (continuum && !broken(i) && !broken(j)) {
          double f4 = 0;
          double axx = (ps.sxx[i] - ps.p[i]) * ei + (ps.sxx[j] - ps.p[j]) * ej - Pi;
          double ayy = (ps.syy[i] - ps.p[i]) * ei + (ps.syy[j] - ps.p[j]) * ej - Pi;
          double axy = ps.sxy[i] * ei + sgn * ps.sxy[j] * ej;
          if (as_eps > 0) {
            // R from σ/(ρ² r), as the stress terms: R/r of the plane value.
            const auto Rj = artificial_stress(ps, j, as_eps);
            const double f = kernel::W(r, hij) * hij * hij * w0;
            f4 = f * f * f * f;
            axx += (Ris[0] + Rj[0] / rj_) * f4;
            ayy += (Ris[1] + Rj[1] / rj_) * f4;
            axy += (Ris[2] + sgn * Rj[2] / rj_) * f4;
          }
          tx = ps.mass[j] * (axx * gx + axy * gy);
          ty = ps.mass[j] * (axy * gx + ayy * gy);
          if (image)
            own_image_x += ps.mass[j] * (((ps.sxx[i] - ps.p[i]) * ei + Ris[0] * f4) * gx +
                                         (ps.sxy[i] * ei + Ris[2] * f4) * gy);
          out.Lxx[i] -= Vj * dvx * gx; out.Lxy[i] -= Vj * dvx * gy;
          out.Lyx[i] -= Vj * dvy * gx; out.Lyy[i] -= Vj * dvy * gy;
        } else {
          if (!continuum && vdotx >= 0) continue;  // separating contact pair: no force
          const double pci = std::max(ps.p[i], 0.0) * ei;
          const double a = -(pci + std::max(ps.p[j], 0.0) * ej) - Pi;
          tx = ps.mass[j] * a * gx;
          ty = ps.mass[j] * a * gy;
          if (image) own_image_x -= ps.mass[j] * pci * gx;
        }
        out.dvx[i] += tx; out.dvy[i] += ty;
        nxx -= Vj * dx * gx;
        out.drho[i] += ps.rho[i] * Vj * vdotx * F;
        out.de[i] -= 0.5 * (dvx * tx + dvy * ty);
      }
    // The ring: ((1 − N) σ_rr − σ_θθ)/(ρ r) less twice i's own radial term
    // against its images; ε̇_θθ = N u_r / r.
    const double srr = (broken(i) ? 0.0 : ps.sxx[i]) - ps.p[i], stt = ps.szz[i] - ps.p[i];
    const double a_ring = ((1.0 - nxx) * srr - stt) / (ri_ * ps.rho[i]) - 2.0 * own_image_x;
    out.dvx[i] += a_ring;
    out.de[i] -= ps.vx[i] * a_ring;
    out.Ltt[i] = nxx * ps.vx[i] / ri_;
    out.drho[i] -= ps.rho[i] * out.Ltt[i];
  }
  return out;
}

Rates pair_loop(const Block& b, bool periodic, double as_eps, int threads,
                solver::Symmetry symmetry = solver::Symmetry::PlaneStrain) {
  solver::GridGeometry geo;
  if (periodic) {
    geo.periodic_x = true;
    geo.period_x0 = 0;
    geo.period_x1 = kPeriod;
  }
  solver::NeighborGrid grid;
  grid.build_levels(b.ps.x.data(), b.ps.y.data(), b.ps.h.data(), b.ps.size(), kernel::kSupport, geo);
  solver::ArtificialStressSettings fix;
  fix.epsilon = as_eps;
  solver::PairForces forces;
  solver::Derivatives d;
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  forces.evaluate(b.ps, grid, b.table, solver::ViscositySettings{}, fix, d, nullptr, symmetry);
  omp_set_num_threads(before);
  return {d.drho, d.dvx, d.dvy, d.de, d.Lxx, d.Lxy, d.Lyx, d.Lyy, d.Ltt, forces.last_pair_count()};
}

// Largest difference of each rate, as a share of that rate's largest value.
double worst_difference(const Rates& a, const Rates& b) {
  double worst = 0;
  const std::vector<double> Rates::* fields[] = {&Rates::drho, &Rates::dvx, &Rates::dvy, &Rates::de, &Rates::Lxx,
                                                 &Rates::Lxy,  &Rates::Lyx, &Rates::Lyy, &Rates::Ltt};
  for (auto f : fields) {
    if ((a.*f).empty() || (b.*f).empty()) continue;  // Ltt: axisymmetric only
    double scale = 0, diff = 0;
    for (std::size_t i = 0; i < (a.*f).size(); ++i) {
      scale = std::max(scale, std::abs((b.*f)[i]));
      diff = std::max(diff, std::abs((a.*f)[i] - (b.*f)[i]));
    }
    if (scale > 0) worst = std::max(worst, diff / scale);
  }
  return worst;
}

}  // namespace

TEST(PairForces, OneVisitPerPairGivesTheDirectGathersRates) {
  for (const bool periodic : {false, true})
    for (const double eps : {0.0, 0.3}) {
      SCOPED_TRACE(testing::Message() << "periodic " << periodic << ", artificial stress " << eps);
      const Block b = make_block(true, 17);
      const Rates ref = direct_gather(b, periodic, eps);
      for (const int threads : {1, 2, 3, 4}) {
        const Rates got = pair_loop(b, periodic, eps, threads);
        // Sums of ~20 terms in another order: rounding, ~1e-15 of the largest.
        EXPECT_LT(worst_difference(got, ref), 1e-12) << threads << " thread(s)";
        if (threads == 1) continue;
        // Other thread counts sum in another order: equal to rounding, not to the bit.
        EXPECT_LT(worst_difference(got, pair_loop(b, periodic, eps, 1)), 1e-13) << threads;
        EXPECT_EQ(got.pairs, ref.pairs);  // i's pairs within the support, i awake
        // A sleeping particle keeps zero rates, though its neighbours feel it.
        for (std::size_t i = 0; i < b.ps.size(); ++i)
          if (b.ps.flags[i] & solver::kInactive) {
            ASSERT_EQ(got.dvx[i], 0.0);
            ASSERT_EQ(got.de[i], 0.0);
            ASSERT_EQ(got.Lxx[i], 0.0);
          }
      }
    }
}

TEST(PairForces, PairTermsConserveMomentumAndEnergy) {
  const Block b = make_block(false, 23);
  for (const int threads : {1, 2, 3, 4}) {
    const Rates got = pair_loop(b, false, 0.3, threads);
    const auto& ps = b.ps;
    double px = 0, py = 0, e = 0, px_abs = 0, py_abs = 0, e_abs = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      px += ps.mass[i] * got.dvx[i];
      py += ps.mass[i] * got.dvy[i];
      px_abs += std::abs(ps.mass[i] * got.dvx[i]);
      py_abs += std::abs(ps.mass[i] * got.dvy[i]);
      const double work = ps.mass[i] * (ps.vx[i] * got.dvx[i] + ps.vy[i] * got.dvy[i]);
      e += ps.mass[i] * got.de[i] + work;
      e_abs += std::abs(work);
    }
    EXPECT_LT(std::abs(px), 1e-13 * px_abs) << threads;
    EXPECT_LT(std::abs(py), 1e-13 * py_abs) << threads;
    EXPECT_LT(std::abs(e), 1e-13 * e_abs) << threads;
  }
}

TEST(PairForces, AxisymmetricOneVisitPerPairGivesTheDirectGathersRates) {
  // The plane block with its first column 0.35-0.65 Δx from the axis, so
  // that the images of the first three columns act; hoop stresses too.
  for (const double eps : {0.0, 0.3}) {
    SCOPED_TRACE(testing::Message() << "artificial stress " << eps);
    Block b = make_block(true, 29);
    std::mt19937_64 rng(31);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t i = 0; i < b.ps.size(); ++i) b.ps.szz[i] = 3e8 * u(rng);
    const Rates ref = direct_axisymmetric_gather(b, eps);
    for (const int threads : {1, 2, 3, 4}) {
      const Rates got = pair_loop(b, false, eps, threads, solver::Symmetry::Axisymmetric);
      EXPECT_LT(worst_difference(got, ref), 1e-12) << threads << " thread(s)";
      EXPECT_EQ(got.pairs, ref.pairs) << threads;  // real pairs per awake side, and image pairs
      for (std::size_t i = 0; i < b.ps.size(); ++i)
        if (b.ps.flags[i] & solver::kInactive) {
          ASSERT_EQ(got.dvx[i], 0.0);
          ASSERT_EQ(got.drho[i], 0.0);
          ASSERT_EQ(got.Ltt[i], 0.0);
        }
    }
  }
}
