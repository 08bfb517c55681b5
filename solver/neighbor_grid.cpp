#include "solver/neighbor_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace whipple::solver {

void NeighborGrid::sort_by_cell(std::size_t n, std::size_t cells) {
  cell_start_.assign(cells + 1, 0);
  order_.resize(n);
  // Below a few thousand particles the team costs more than it saves.
  const bool threaded = n >= 8192;
#pragma omp parallel if (threaded)
  {
    int team = 1, t = 0;
#ifdef _OPENMP
    team = omp_get_num_threads();
    t = omp_get_thread_num();
#endif
#pragma omp single
    thread_counts_.assign(static_cast<std::size_t>(team) * cells, 0);
    // Thread t owns indices [lo, hi): the chunks in thread order are the
    // index order, so offsets taken in that order keep the sort stable and
    // the result the same for any number of threads.
    const std::size_t lo = n * t / team, hi = n * (t + 1) / team;
    std::uint32_t* mine = thread_counts_.data() + static_cast<std::size_t>(t) * cells;
    for (std::size_t i = lo; i < hi; ++i) ++mine[cell_of_[i]];
#pragma omp barrier
    // Per cell: each thread's first slot relative to the cell's start, and
    // the cell's count.
#pragma omp for schedule(static)
    for (std::size_t c = 0; c < cells; ++c) {
      std::uint32_t run = 0;
      for (int k = 0; k < team; ++k) {
        std::uint32_t& v = thread_counts_[static_cast<std::size_t>(k) * cells + c];
        const std::uint32_t count = v;
        v = run;
        run += count;
      }
      cell_start_[c + 1] = run;
    }
#pragma omp single
    for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
    for (std::size_t i = lo; i < hi; ++i) {
      const std::uint32_t c = cell_of_[i];
      order_[cell_start_[c] + mine[c]++] = static_cast<std::uint32_t>(i);
    }
  }
}

void NeighborGrid::build(const double* x, const double* y, std::size_t n, double cell_size,
                         const GridGeometry& geometry) {
  geometry_ = geometry;
  double xmin = std::numeric_limits<double>::max(), xmax = -xmin;
  double ymin = xmin, ymax = -xmin;
#pragma omp parallel for reduction(min : xmin, ymin) reduction(max : xmax, ymax)
  for (std::size_t i = 0; i < n; ++i) {
    xmin = std::min(xmin, x[i]); xmax = std::max(xmax, x[i]);
    ymin = std::min(ymin, y[i]); ymax = std::max(ymax, y[i]);
  }
  if (n == 0) { xmin = xmax = ymin = ymax = 0; }

  double x0, cell_w;
  if (geometry.periodic_x) {
    const double L = geometry.period_x1 - geometry.period_x0;
    ncx_ = std::max(1, static_cast<int>(std::floor(L / cell_size)));
    cell_w = L / ncx_;  // ≥ cell_size, so the 3×3 block still covers the support
    x0 = geometry.period_x0;
  } else {
    cell_w = cell_size;
    x0 = xmin;
    ncx_ = static_cast<int>(std::floor((xmax - xmin) / cell_w)) + 1;
  }
  const double y0 = ymin;
  ncy_ = static_cast<int>(std::floor((ymax - ymin) / cell_size)) + 1;
  const double cells = static_cast<double>(ncx_) * ncy_;
  if (!(cells < 2.0e8))
    throw std::runtime_error("neighbour grid would need " + std::to_string(cells) +
                             " cells: particles have spread far beyond the bodies (set a domain box)");

  cell_x_.resize(n); cell_y_.resize(n); cell_of_.resize(n);
  const double inv_w = 1.0 / cell_w, inv_h = 1.0 / cell_size;
#pragma omp parallel for
  for (std::size_t i = 0; i < n; ++i) {
    int cx = static_cast<int>(std::floor((x[i] - x0) * inv_w));
    int cy = static_cast<int>(std::floor((y[i] - y0) * inv_h));
    cx = std::clamp(cx, 0, ncx_ - 1);
    cy = std::clamp(cy, 0, ncy_ - 1);
    cell_x_[i] = cx; cell_y_[i] = cy;
    cell_of_[i] = static_cast<std::uint32_t>(cy) * ncx_ + cx;
  }
  sort_by_cell(n, cell_count());
  // The same cells as one level, so for_each_candidate_range() also works on
  // this grid for particles with support · h ≤ cell_size.
  Level L;
  L.h_max = 0.5 * cell_size;
  L.x0 = x0;
  L.y0 = y0;
  L.inv_w = inv_w;
  L.inv_h = inv_h;
  L.ncx = ncx_;
  L.ncy = ncy_;
  support_ = 2.0;
  levels_.assign(1, L);
}

namespace {

// The extent, largest h and count of each smoothing-length level.
struct LevelBox {
  double xmin = std::numeric_limits<double>::max(), xmax = -std::numeric_limits<double>::max();
  double ymin = std::numeric_limits<double>::max(), ymax = -std::numeric_limits<double>::max();
  double hmax = 0;
  std::size_t count = 0;
};

std::vector<LevelBox> level_boxes(const double* x, const double* y, const double* h, std::size_t n,
                                  const std::vector<std::uint8_t>& level_of, int nlevels) {
  std::vector<LevelBox> box(nlevels);
#pragma omp parallel
  {
    std::vector<LevelBox> mine(nlevels);
#pragma omp for schedule(static) nowait
    for (std::size_t i = 0; i < n; ++i) {
      LevelBox& b = mine[level_of[i]];
      b.xmin = std::min(b.xmin, x[i]); b.xmax = std::max(b.xmax, x[i]);
      b.ymin = std::min(b.ymin, y[i]); b.ymax = std::max(b.ymax, y[i]);
      b.hmax = std::max(b.hmax, h[i]);
      ++b.count;
    }
    // min, max and sums: the same boxes in any merge order.
#pragma omp critical
    for (int l = 0; l < nlevels; ++l) {
      LevelBox& b = box[l];
      const LevelBox& m = mine[l];
      b.xmin = std::min(b.xmin, m.xmin); b.xmax = std::max(b.xmax, m.xmax);
      b.ymin = std::min(b.ymin, m.ymin); b.ymax = std::max(b.ymax, m.ymax);
      b.hmax = std::max(b.hmax, m.hmax);
      b.count += m.count;
    }
  }
  return box;
}

}  // namespace

void NeighborGrid::sort_sparse_rows() {
  // Sparse rows: by column, then by index (the order a dense level's counting
  // sort gives), so the traversal order does not depend on the layout.
  for (const Level& L : levels_) {
    if (!L.sparse) continue;
#pragma omp parallel for schedule(dynamic, 64)
    for (int r = 0; r < L.ncy; ++r) {
      const std::size_t b = L.cell_offset + static_cast<std::size_t>(r);
      auto* first = order_.data() + cell_start_[b];
      auto* last = order_.data() + cell_start_[b + 1];
      if (last - first > 1)
        std::sort(first, last, [&](std::uint32_t p, std::uint32_t q) {
          return cell_x_[p] != cell_x_[q] ? cell_x_[p] < cell_x_[q] : p < q;
        });
    }
  }
}

void NeighborGrid::build_levels(const double* x, const double* y, const double* h, std::size_t n,
                                double support, const GridGeometry& geometry) {
  geometry_ = geometry;
  support_ = support;
  levels_.clear();
  order_.resize(n);
  cell_x_.clear();
  cell_y_.clear();
  ncx_ = ncy_ = 0;
  if (n == 0) {
    cell_start_.assign(1, 0);
    return;
  }
  double hmin = std::numeric_limits<double>::max();
#pragma omp parallel for reduction(min : hmin)
  for (std::size_t i = 0; i < n; ++i) hmin = std::min(hmin, h[i]);
  if (!(hmin > 0)) throw std::runtime_error("neighbour grid: a particle has a non-positive smoothing length");

  // Level of each particle; a factor 2 of h per level, at most 32 levels.
  constexpr int kMaxLevels = 32;
  level_of_.resize(n);
  int nlevels = 1;
#pragma omp parallel for reduction(max : nlevels)
  for (std::size_t i = 0; i < n; ++i) {
    const int l = std::clamp(static_cast<int>(std::floor(std::log2(h[i] / hmin) + 1e-9)), 0, kMaxLevels - 1);
    level_of_[i] = static_cast<std::uint8_t>(l);
    nlevels = std::max(nlevels, l + 1);
  }
  const std::vector<LevelBox> box = level_boxes(x, y, h, n, level_of_, nlevels);
  // Each non-empty level gets cells of side support × its largest h.
  std::vector<int> level_index(nlevels, -1);
  std::size_t cells = 0;
  for (int l = 0; l < nlevels; ++l) {
    const LevelBox& b = box[l];
    if (b.count == 0) continue;
    Level L;
    L.h_max = b.hmax;
    const double side = support * b.hmax;
    double w = side;
    if (geometry.periodic_x) {
      const double period = geometry.period_x1 - geometry.period_x0;
      L.ncx = std::max(1, static_cast<int>(std::floor(period / side)));
      w = period / L.ncx;  // ≥ side
      L.x0 = geometry.period_x0;
    } else {
      L.ncx = static_cast<int>(std::floor((b.xmax - b.xmin) / w)) + 1;
      L.x0 = b.xmin;
    }
    L.y0 = b.ymin;
    L.ncy = static_cast<int>(std::floor((b.ymax - b.ymin) / side)) + 1;
    L.inv_w = 1.0 / w;
    L.inv_h = 1.0 / side;
    L.cell_offset = cells;
    const double c = static_cast<double>(L.ncx) * L.ncy;
    // A level with far more cells than particles keeps one bucket per row.
    L.sparse = c > 4.0 * static_cast<double>(b.count) + 4096.0;
    const double buckets = L.sparse ? static_cast<double>(L.ncy) : c;
    if (!(cells + buckets < 2.0e8))
      throw std::runtime_error("neighbour grid would need more than 2e8 cells: particles have spread far "
                               "beyond the bodies (set a domain box)");
    cells += static_cast<std::size_t>(buckets);
    level_index[l] = static_cast<int>(levels_.size());
    levels_.push_back(L);
  }

  cell_of_.resize(n);
  col_sorted_.resize(n);
  cell_x_.resize(n);  // column of each particle, for the sparse levels' sort
#pragma omp parallel for
  for (std::size_t i = 0; i < n; ++i) {
    const Level& L = levels_[level_index[level_of_[i]]];
    const int cx = std::clamp(static_cast<int>(std::floor((x[i] - L.x0) * L.inv_w)), 0, L.ncx - 1);
    const int cy = std::clamp(static_cast<int>(std::floor((y[i] - L.y0) * L.inv_h)), 0, L.ncy - 1);
    cell_x_[i] = cx;
    const std::size_t bucket = L.sparse ? static_cast<std::size_t>(cy) : static_cast<std::size_t>(cy) * L.ncx + cx;
    cell_of_[i] = static_cast<std::uint32_t>(L.cell_offset + bucket);
  }
  sort_by_cell(n, cells);
  sort_sparse_rows();
#pragma omp parallel for
  for (std::size_t k = 0; k < n; ++k) col_sorted_[k] = cell_x_[order_[k]];
  cell_x_.clear();
}

}  // namespace whipple::solver
