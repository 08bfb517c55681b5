#pragma once
// Cell-linked list by counting sort. build(): one grid of square cells of
// side ≥ the largest kernel support (2 h_max), so every neighbour of a
// particle lies in the 3×3 block of cells around it. build_levels(): one grid
// per level of smoothing length (the solver's pair loop), so small particles
// search small cells. Building is O(N + cells) for a dense level and
// O(N + rows) for a sparse one (its rows are buckets sorted by column); the
// sorted order, the same either way, doubles as a locality-preserving
// traversal order.
#include <cstddef>
#include <cmath>
#include <algorithm>
#include <cstdint>
#include <vector>

namespace whipple::solver {

struct GridGeometry {
  bool periodic_x = false;
  double period_x0 = 0, period_x1 = 0;  // periodic interval in x
};

class NeighborGrid {
 public:
  // Bins n particles at (x, y) into cells of side ≥ cell_size (one level).
  void build(const double* x, const double* y, std::size_t n, double cell_size,
             const GridGeometry& geometry);

  // Bins particles by smoothing length into levels, each spanning a factor 2
  // of h (level ℓ holds h_min·2^ℓ ≤ h < h_min·2^(ℓ+1)), each with its own
  // cells of side kSupport × the level's largest h. A graded model (a fine
  // debris cloud and core, a coarse far field) then searches small cells for
  // small particles instead of cells sized by the largest h anywhere. The
  // sorted order is by level, then by cell. Query with
  // for_each_candidate_range(); the 3×3 accessors below are for build().
  void build_levels(const double* x, const double* y, const double* h, std::size_t n,
                    double support, const GridGeometry& geometry);

  // Visits contiguous ranges [begin, end) of the sorted order that together
  // hold every particle j with |x_i − x_j| < support·(h_i + h_j)/2, for a
  // particle at (xi, yi) with smoothing length hi (grid of build_levels()).
  template <class F>
  void for_each_candidate_range(double xi, double yi, double hi, F&& f) const {
    for (const Level& L : levels_) {
      const double reach = 0.5 * support_ * (hi + L.h_max);
      int r0 = static_cast<int>(std::floor((yi - reach - L.y0) * L.inv_h));
      int r1 = static_cast<int>(std::floor((yi + reach - L.y0) * L.inv_h));
      if (r1 < 0 || r0 >= L.ncy) continue;
      r0 = r0 < 0 ? 0 : r0;
      r1 = r1 >= L.ncy ? L.ncy - 1 : r1;
      int c0 = static_cast<int>(std::floor((xi - reach - L.x0) * L.inv_w));
      int c1 = static_cast<int>(std::floor((xi + reach - L.x0) * L.inv_w));
      // Up to two column spans per row: one, or two when a periodic row wraps.
      int a0, a1, b0 = 1, b1 = 0;
      if (!geometry_.periodic_x) {
        if (c1 < 0 || c0 >= L.ncx) continue;
        a0 = c0 < 0 ? 0 : c0;
        a1 = c1 >= L.ncx ? L.ncx - 1 : c1;
      } else if (c1 - c0 + 1 >= L.ncx) {
        a0 = 0;
        a1 = L.ncx - 1;
      } else {
        a0 = ((c0 % L.ncx) + L.ncx) % L.ncx;
        a1 = ((c1 % L.ncx) + L.ncx) % L.ncx;
        if (a1 < a0) {  // wraps: [a0, ncx) and [0, a1]
          b0 = 0;
          b1 = a1;
          a1 = L.ncx - 1;
        }
      }
      if (L.sparse) {
        // One bucket per row, its particles sorted by column: the span's
        // range by binary search on the columns.
        for (int r = r0; r <= r1; ++r) {
          const std::size_t b = L.cell_offset + static_cast<std::size_t>(r);
          const std::int32_t* first = col_sorted_.data() + cell_start_[b];
          const std::int32_t* last = col_sorted_.data() + cell_start_[b + 1];
          if (first == last) continue;
          auto span = [&](int lo, int hi) {
            const std::int32_t* a = std::lower_bound(first, last, lo);
            const std::int32_t* e = std::upper_bound(a, last, hi);
            if (a < e)
              f(static_cast<std::uint32_t>(a - col_sorted_.data()), static_cast<std::uint32_t>(e - col_sorted_.data()));
          };
          span(a0, a1);
          if (b0 <= b1) span(b0, b1);
        }
        continue;
      }
      for (int r = r0; r <= r1; ++r) {
        const std::uint32_t* row = cell_start_.data() + L.cell_offset + static_cast<std::size_t>(r) * L.ncx;
        if (row[a0] < row[a1 + 1]) f(row[a0], row[a1 + 1]);
        if (b0 <= b1 && row[b0] < row[b1 + 1]) f(row[b0], row[b1 + 1]);
      }
    }
  }
  std::size_t level_count() const { return levels_.size(); }

  std::size_t cell_count() const { return static_cast<std::size_t>(ncx_) * ncy_; }
  int ncx() const { return ncx_; }
  int ncy() const { return ncy_; }
  // order[k]: the particle at sorted position k.
  const std::vector<std::uint32_t>& order() const { return order_; }
  // Particles of cell c are order[cell_start[c] .. cell_start[c+1]).
  const std::vector<std::uint32_t>& cell_start() const { return cell_start_; }
  // Cell coordinates of each particle, by particle index.
  const std::vector<std::int32_t>& cell_x() const { return cell_x_; }
  const std::vector<std::int32_t>& cell_y() const { return cell_y_; }
  bool periodic_x() const { return geometry_.periodic_x; }
  double period() const { return geometry_.period_x1 - geometry_.period_x0; }

  // Visits the up to three contiguous sorted ranges [begin, end) that make up
  // row cy of the 3-cell block around cx (merged into one unless it wraps).
  template <class F>
  void for_each_row_range(int cx, int cy, F&& f) const {
    if (cy < 0 || cy >= ncy_) return;
    const std::size_t row = static_cast<std::size_t>(cy) * ncx_;
    if (!geometry_.periodic_x || (cx >= 1 && cx + 1 < ncx_) || ncx_ < 3) {
      const int lo = cx > 0 ? cx - 1 : 0;
      const int hi = cx + 1 < ncx_ ? cx + 1 : ncx_ - 1;
      f(cell_start_[row + lo], cell_start_[row + hi + 1]);
      return;
    }
    for (int d = -1; d <= 1; ++d) {
      int c = cx + d;
      if (c < 0) c += ncx_;
      if (c >= ncx_) c -= ncx_;
      f(cell_start_[row + c], cell_start_[row + c + 1]);
    }
  }

 private:
  GridGeometry geometry_;
  int ncx_ = 0, ncy_ = 0;
  std::vector<std::uint32_t> order_, cell_start_;
  std::vector<std::uint32_t> thread_counts_;  // per-thread histograms of the counting sort
  std::vector<std::int32_t> cell_x_, cell_y_;
  std::vector<std::uint32_t> cell_of_;

  struct Level {
    double h_max = 0;           // largest h in the level
    double x0 = 0, y0 = 0;      // lower-left corner of its cells
    double inv_w = 0, inv_h = 0;  // 1 / cell width, 1 / cell height
    int ncx = 0, ncy = 0;
    // Dense: ncx × ncy buckets, one per cell, from cell_offset in cell_start_.
    // Sparse (far more cells than particles, as in a spread debris cloud):
    // ncy buckets, one per row, whose particles are sorted by column
    // (col_sorted_), so building costs O(N + rows), not O(cells).
    bool sparse = false;
    std::size_t cell_offset = 0;  // its first bucket in cell_start_
  };
  std::vector<std::int32_t> col_sorted_;  // column of the particle at each sorted position
  std::vector<Level> levels_;
  double support_ = 2.0;
  std::vector<std::uint8_t> level_of_;

  // cell_start_ and order_ from cell_of_: a stable counting sort (particles
  // of a cell in index order), threaded over contiguous index chunks.
  void sort_by_cell(std::size_t n, std::size_t cells);
  // The rows of the sparse levels: by column, then by index.
  void sort_sparse_rows();
};

}  // namespace whipple::solver
