// The level grid (NeighborGrid::build_levels): for particles of very
// different smoothing lengths, the visited ranges hold every pair within the
// kernel support |x_i − x_j| < 2 (h_i + h_j)/2 — checked against all pairs —
// also across a periodic boundary, and a fine particle visits far fewer
// candidates than with one grid sized by the largest h.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <algorithm>
#include <random>
#include <vector>

#include "solver/kernel.h"
#include "solver/neighbor_grid.h"

using whipple::solver::GridGeometry;
using whipple::solver::NeighborGrid;
namespace kernel = whipple::solver::kernel;

namespace {

struct Cloud {
  std::vector<double> x, y, h;
};

// A fine patch (h = 0.15), a medium band (0.3) and a coarse field (0.6 to
// 2.4) in [0, 100) × [0, 40), with a few odd sizes between levels.
Cloud graded_cloud() {
  Cloud c;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto add = [&](double x0, double x1, double y0, double y1, double h, int n) {
    for (int k = 0; k < n; ++k) {
      c.x.push_back(x0 + (x1 - x0) * u(rng));
      c.y.push_back(y0 + (y1 - y0) * u(rng));
      c.h.push_back(h * (1.0 + 0.1 * u(rng)));
    }
  };
  add(45, 55, 20, 30, 0.15, 4000);
  add(30, 70, 10, 20, 0.3, 3000);
  add(0, 100, 0, 10, 0.6, 1500);
  add(0, 100, 0, 5, 2.4, 300);
  add(0, 100, 0, 40, 0.21, 50);
  return c;
}

double min_image(double d, bool periodic, double period) {
  if (!periodic) return d;
  if (d > 0.5 * period) return d - period;
  if (d < -0.5 * period) return d + period;
  return d;
}

// Pairs found through the grid and by brute force; returns the candidates visited.
std::uint64_t compare(const Cloud& c, const NeighborGrid& g, bool periodic, double period, std::size_t& missing,
                      std::size_t& pairs) {
  const auto& order = g.order();
  const std::size_t n = c.x.size();
  std::vector<std::uint32_t> pos(n);
  for (std::size_t k = 0; k < n; ++k) pos[order[k]] = static_cast<std::uint32_t>(k);
  std::uint64_t candidates = 0;
  missing = pairs = 0;
  std::vector<char> seen(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::fill(seen.begin(), seen.end(), 0);
    g.for_each_candidate_range(c.x[i], c.y[i], c.h[i], [&](std::uint32_t b, std::uint32_t e) {
      for (std::uint32_t k = b; k < e; ++k) seen[order[k]] = 1;
      candidates += e - b;
    });
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double dx = min_image(c.x[i] - c.x[j], periodic, period), dy = c.y[i] - c.y[j];
      const double reach = 0.5 * kernel::kSupport * (c.h[i] + c.h[j]);
      if (dx * dx + dy * dy < reach * reach) {
        ++pairs;
        if (!seen[j]) ++missing;
      }
    }
  }
  return candidates;
}

}  // namespace

TEST(NeighborGrid, LevelsFindEveryPairWithinTheSupport) {
  const Cloud c = graded_cloud();
  NeighborGrid g;
  g.build_levels(c.x.data(), c.y.data(), c.h.data(), c.x.size(), kernel::kSupport, {});
  // Levels of h_min·2^ℓ: 0.15-0.23 (ℓ 0), 0.3-0.33 (1), 0.6-0.66 (2), 2.4-2.64
  // (4); ℓ = 3 (1.2-2.4) is empty and gets no cells.
  EXPECT_EQ(g.level_count(), 4u);
  std::size_t missing = 0, pairs = 0;
  const std::uint64_t levels = compare(c, g, false, 0, missing, pairs);
  EXPECT_EQ(missing, 0u) << "of " << pairs << " pairs";
  EXPECT_GT(pairs, 100000u);

  // One grid with cells of 2 h_max finds them too, visiting many more candidates.
  double hmax = 0;
  for (double h : c.h) hmax = std::max(hmax, h);
  NeighborGrid single;
  single.build(c.x.data(), c.y.data(), c.x.size(), kernel::kSupport * hmax, {});
  std::size_t missing1 = 0, pairs1 = 0;
  const std::uint64_t one = compare(c, single, false, 0, missing1, pairs1);
  EXPECT_EQ(missing1, 0u);
  EXPECT_EQ(pairs1, pairs);
  // The fine patch alone: 4000 particles in 100 area units, each scanning at
  // least (4 × 2.64)² ≈ 112 area units with single cells of 5.3: ≥ 4000·40·112.
  EXPECT_LT(5 * levels, one) << "levels " << levels << " single " << one;
}

TEST(NeighborGrid, LevelsWrapAcrossAPeriodicBoundary) {
  Cloud c = graded_cloud();
  GridGeometry geo;
  geo.periodic_x = true;
  geo.period_x0 = 0;
  geo.period_x1 = 100;
  // Move the fine patch onto the seam so its pairs cross it.
  for (std::size_t i = 0; i < 4000; ++i) c.x[i] = std::fmod(c.x[i] + 50.0, 100.0);
  NeighborGrid g;
  g.build_levels(c.x.data(), c.y.data(), c.h.data(), c.x.size(), kernel::kSupport, geo);
  std::size_t missing = 0, pairs = 0;
  compare(c, g, true, 100, missing, pairs);
  EXPECT_EQ(missing, 0u) << "of " << pairs << " pairs";
  EXPECT_GT(pairs, 100000u);
}

namespace {

// A spray: 40 fragments of 30 particles (h ≈ 0.15, within 0.5 of their
// centre) scattered over [0, 1000) × [0, 400), as a debris cloud spreads.
// Its level has (1000/0.33)·(400/0.33) ≈ 3.7 million cells for 1 200
// particles, far above 4 × 1 200 + 4 096: it is kept as sparse rows.
Cloud spray() {
  Cloud c;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int f = 0; f < 40; ++f) {
    const double cx = 1000 * u(rng), cy = 400 * u(rng);
    for (int k = 0; k < 30; ++k) {
      c.x.push_back(cx + u(rng) - 0.5);
      c.y.push_back(cy + u(rng) - 0.5);
      c.h.push_back(0.15 * (1.0 + 0.1 * u(rng)));
    }
  }
  return c;
}

}  // namespace

TEST(NeighborGrid, ASparseSprayFindsEveryPairThroughItsRows) {
  const Cloud c = spray();
  NeighborGrid g;
  g.build_levels(c.x.data(), c.y.data(), c.h.data(), c.x.size(), kernel::kSupport, {});
  std::size_t missing = 0, pairs = 0;
  const std::uint64_t candidates = compare(c, g, false, 0, missing, pairs);
  EXPECT_EQ(missing, 0u) << "of " << pairs << " pairs";
  EXPECT_GT(pairs, 5000u);
  // Only the fragment itself is visited: at most its 30 particles each.
  EXPECT_LE(candidates, 30u * c.x.size());
  // The sorted order is by row, then column, then index: a permutation.
  std::vector<std::uint32_t> sorted(g.order().begin(), g.order().end());
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], k);
}

TEST(NeighborGrid, ASparseSprayWrapsAcrossAPeriodicBoundary) {
  Cloud c = spray();
  // The first fragment straddles the seam at x = 0 / 1000.
  for (int k = 0; k < 30; ++k) c.x[k] = std::fmod(c.x[k] - c.x[0] + 1000.2, 1000.0);
  GridGeometry geo;
  geo.periodic_x = true;
  geo.period_x0 = 0;
  geo.period_x1 = 1000;
  NeighborGrid g;
  g.build_levels(c.x.data(), c.y.data(), c.h.data(), c.x.size(), kernel::kSupport, geo);
  std::size_t missing = 0, pairs = 0;
  compare(c, g, true, 1000, missing, pairs);
  EXPECT_EQ(missing, 0u) << "of " << pairs << " pairs";
  EXPECT_GT(pairs, 5000u);
}
