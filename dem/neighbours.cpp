// The neighbour lists: a cell list sorted into a half Verlet list (CSR rows) with a skin, the
// grains reordered by cell for locality, the Cundall history carried across a rebuild, and the
// thread blocks of the pair kernel (dem/engine.hpp, "Determinism").
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>
#include <utility>
#include <vector>

#include <omp.h>

#include "dem/engine.hpp"
#include "dem/engine_internal.hpp"

namespace scincus::dem {

void Engine::build_neighbours() {
  const int n = int(p_.size());
  ++builds_;
  force_rebuild_ = false;
  max_displacement2_ = 0.0;
  if (n == 0) {
    row_start_.assign(1, 0);
    pair_j_.clear();
    pairs_->resize_history(0);
    build_blocks();
    return;
  }
  double r_max = 0.0;
  double lo[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                  std::numeric_limits<double>::max()};
  double hi[3] = {-lo[0], -lo[1], -lo[2]};
  for (int i = 0; i < n; ++i) {
    r_max = std::max(r_max, p_.radius[i]);
    const double q[3] = {p_.x[i], p_.y[i], p_.z[i]};
    for (int d = 0; d < 3; ++d) {
      if (!std::isfinite(q[d])) throw BlowUp("a grain position is not finite (NaN or inf)");
      lo[d] = std::min(lo[d], q[d]);
      hi[d] = std::max(hi[d], q[d]);
    }
  }
  const double skin = options_.skin_m;
  cell_size_ = 2.0 * r_max + skin;
  // Cell dimension d is the grains' axis axis[d], the longest extent outermost (d = 2): the thread
  // blocks are contiguous in cell order, so they meet across the bed's smallest cross-section. A
  // bed 20 × 10 cm wide and 2.8 cm deep, numbered height outermost, was split by a horizontal
  // plane of 200 cm², whose crossing pairs a thread computes apart from its rows; numbered length
  // outermost, a vertical one of 28 cm². Ties keep z outermost, then y.
  int axis[3] = {0, 1, 2};
  std::stable_sort(axis, axis + 3, [&](int a, int b) { return hi[a] - lo[a] < hi[b] - lo[b]; });
  double cell_length[3];
  for (int d = 0; d < 3; ++d) {
    const double extent = hi[axis[d]] - lo[axis[d]];
    cells_[d] = std::max(1, int(std::min(1024.0, std::floor(extent / cell_size_))));
    cell_length[d] = std::max(cell_size_, extent / cells_[d]);
  }
  const int cell_count = cells_[0] * cells_[1] * cells_[2];
  auto cell_index = [&](int i) {
    const double q[3] = {p_.x[i], p_.y[i], p_.z[i]};
    int c[3];
    for (int d = 0; d < 3; ++d) {
      c[d] = std::clamp(int((q[axis[d]] - lo[axis[d]]) / cell_length[d]), 0, cells_[d] - 1);
    }
    return (c[2] * cells_[1] + c[1]) * cells_[0] + c[0];
  };
  cell_of_.resize(n);
  for (int i = 0; i < n; ++i) cell_of_[i] = cell_index(i);
  // Counting sort by cell: the order grains are stored in (reordering, for locality) and the
  // start of each cell's range.
  cell_start_.assign(cell_count + 1, 0);
  for (int i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (int c = 0; c < cell_count; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_order_.resize(n);
  {
    std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (int i = 0; i < n; ++i) cell_order_[fill[cell_of_[i]]++] = i;
  }
  // Cundall history of the old list, in (first, second) order of the NEW indices.
  struct Carried {
    int a, b;
    double hx, hy, hz;
  };
  std::vector<Carried> carried;
  const bool reorder = options_.reorder_every > 0 && (builds_ - 1) % options_.reorder_every == 0;
  std::vector<int> old_to_new(n);
  if (reorder) {
    for (int i = 0; i < n; ++i) old_to_new[cell_order_[i]] = i;
  } else {
    std::iota(old_to_new.begin(), old_to_new.end(), 0);
  }
  if (pairs_->history && !pair_j_.empty() && row_start_.size() == std::size_t(n) + 1) {
    for (int i = 0; i < n; ++i) {
      for (int k = row_start_[i]; k < row_start_[i + 1]; ++k) {
        if (pairs_->hx[k] == 0.0 && pairs_->hy[k] == 0.0 && pairs_->hz[k] == 0.0) continue;
        int a = old_to_new[i], b = old_to_new[pair_j_[k]];
        double s = 1.0;
        if (a > b) std::swap(a, b), s = -1.0;
        carried.push_back({a, b, s * pairs_->hx[k], s * pairs_->hy[k], s * pairs_->hz[k]});
      }
    }
    std::sort(carried.begin(), carried.end(), [](const Carried& l, const Carried& r) {
      return std::tie(l.a, l.b) < std::tie(r.a, r.b);
    });
  }
  if (reorder) {
    p_.permute(cell_order_);
    for (auto& e : effects_) e->on_reorder(cell_order_);
    std::vector<int> sorted_cells(n);
    for (int i = 0; i < n; ++i) sorted_cells[i] = cell_of_[cell_order_[i]];
    cell_of_.swap(sorted_cells);
    std::iota(cell_order_.begin(), cell_order_.end(), 0);
  }
  // Cell ranges now refer to cell_order_ (identity after a reorder).
  const double* x = p_.x.data();
  const double* y = p_.y.data();
  const double* z = p_.z.data();
  const double* r = p_.radius.data();
  // The rows, in parallel: each thread lists the rows of its contiguous share of grains into its
  // own buffer, then the buffers are laid end to end in thread order, so the list is the same for
  // any number of threads (a serial search was the longest serial phase of a settling bed).
  row_start_.assign(n + 1, 0);
  row_touching_.assign(n, 0);
  std::vector<std::vector<int>> rows_of(static_cast<std::size_t>(threads_));
  std::vector<int> row_length(n, 0);
#pragma omp parallel num_threads(threads_)
  {
    const auto [first, last] = thread_range(n);
    std::vector<int>& mine = rows_of[std::size_t(omp_get_thread_num())];
    mine.clear();
    std::vector<int> candidates;
    for (int i = first; i < last; ++i) {
      int touching = 0;
      // Cell coordinates in the cell dimensions (axis[] above), innermost first.
      const int c = cell_of_[i];
      const int cx = c % cells_[0], cy = (c / cells_[0]) % cells_[1],
                cz = c / (cells_[0] * cells_[1]);
      candidates.clear();
      for (int dz = -1; dz <= 1; ++dz) {
        const int z2 = cz + dz;
        if (z2 < 0 || z2 >= cells_[2]) continue;
        for (int dy = -1; dy <= 1; ++dy) {
          const int y2 = cy + dy;
          if (y2 < 0 || y2 >= cells_[1]) continue;
          for (int dx = -1; dx <= 1; ++dx) {
            const int x2 = cx + dx;
            if (x2 < 0 || x2 >= cells_[0]) continue;
            const int cell = (z2 * cells_[1] + y2) * cells_[0] + x2;
            for (int s = cell_start_[cell]; s < cell_start_[cell + 1]; ++s) {
              const int j = cell_order_[s];
              if (j <= i) continue;
              const double ddx = x[j] - x[i], ddy = y[j] - y[i], ddz = z[j] - z[i];
              const double contact = r[i] + r[j], reach = contact + skin;
              const double d2 = ddx * ddx + ddy * ddy + ddz * ddz;
              if (d2 < reach * reach) {
                candidates.push_back(j);
                touching += d2 < contact * contact;
              }
            }
          }
        }
      }
      std::sort(candidates.begin(), candidates.end());
      mine.insert(mine.end(), candidates.begin(), candidates.end());
      row_length[i] = int(candidates.size());
      row_touching_[i] = touching;
    }
  }
  for (int i = 0; i < n; ++i) row_start_[i + 1] = row_start_[i] + row_length[i];
  pair_j_.clear();
  pair_j_.reserve(std::size_t(row_start_[n]));
  for (const auto& rows : rows_of) pair_j_.insert(pair_j_.end(), rows.begin(), rows.end());
  pairs_->resize_history(pair_j_.size());
  build_blocks();
  if (!carried.empty()) {
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (int i = 0; i < n; ++i) {
      for (int k = row_start_[i]; k < row_start_[i + 1]; ++k) {
        const Carried key{i, pair_j_[k], 0, 0, 0};
        auto it = std::lower_bound(carried.begin(), carried.end(), key,
                                   [](const Carried& l, const Carried& rr) {
                                     return std::tie(l.a, l.b) < std::tie(rr.a, rr.b);
                                   });
        if (it != carried.end() && it->a == i && it->b == pair_j_[k]) {
          pairs_->hx[k] = it->hx;
          pairs_->hy[k] = it->hy;
          pairs_->hz[k] = it->hz;
        }
      }
    }
  }
  x0_ = p_.x;
  y0_ = p_.y;
  z0_ = p_.z;
}

void Engine::build_blocks() {
  Blocks& b = *blocks_;
  const int n = int(p_.size());
  const int count = std::max(1, std::min(threads_, n));
  // Boundaries balance the work: per grain its listed pairs (each tested for contact), its
  // touching ones and wall contacts (the contact law: several times the test) and its own update.
  // Listed pairs alone split a bed whose contacts crowd at the bottom into a bottom block with
  // most of the contact work, when height is the outermost cell dimension (a tall column).
  constexpr double kPerTouching = 4.0, kPerGrain = 2.0;
  b.start.assign(std::size_t(count) + 1, n);
  b.start[0] = 0;
  std::vector<double> work_before(std::size_t(n) + 1, 0.0);  // work of grains [0, i)
  for (int i = 0; i < n; ++i) {
    const double listed = double(row_start_[i + 1] - row_start_[i]);
    const double touching = row_touching_.size() == std::size_t(n) ? row_touching_[i] : 0;
    work_before[std::size_t(i) + 1] =
        work_before[std::size_t(i)] + listed + kPerTouching * touching + kPerGrain;
    // A wall contact runs the same contact law (the fused walls of finish_block); an end wall's
    // all fall in one block.
    for (const Wall& w : walls_) {
      const double dist = dot(Vec3{p_.x[i], p_.y[i], p_.z[i]} - w.point, w.normal);
      if (dist < p_.radius[i]) work_before[std::size_t(i) + 1] += kPerTouching;
    }
  }
  const double total = work_before[std::size_t(n)];
  for (int blk = 1, i = 0; blk < count; ++blk) {
    const double target = total * blk / count;
    while (i < n && work_before[std::size_t(i)] < target) ++i;
    b.start[std::size_t(blk)] = i;
  }
  b.row_split.resize(std::size_t(n));
  b.pair_i.resize(pair_j_.size());
  for (int i = 0; i < n; ++i) {
    std::fill(b.pair_i.begin() + row_start_[i], b.pair_i.begin() + row_start_[i + 1], i);
  }
  b.cross_start.assign(std::size_t(count) + 1, 0);
  b.incoming.clear();
  b.cross_pair.clear();
  int cross = 0;
  for (int blk = 0; blk < count; ++blk) {
    const int hi = b.start[std::size_t(blk) + 1];
    b.cross_start[std::size_t(blk)] = cross;
    for (int i = b.start[std::size_t(blk)]; i < hi; ++i) {
      const int* row = pair_j_.data() + row_start_[i];
      const int* end = pair_j_.data() + row_start_[i + 1];
      const int* split = std::lower_bound(row, end, hi);
      b.row_split[std::size_t(i)] = int(split - pair_j_.data());
      for (const int* k = split; k < end; ++k) {
        b.cross_pair.push_back(int(k - pair_j_.data()));
        b.incoming.emplace_back(*k, cross++);
      }
    }
  }
  b.cross_start[std::size_t(count)] = cross;
  // By second grain, and for one grain by cross index (= ascending first grain).
  std::sort(b.incoming.begin(), b.incoming.end());
  b.incoming_start.resize(std::size_t(count) + 1);
  for (int blk = 0; blk <= count; ++blk) {
    const int lo = blk < count ? b.start[std::size_t(blk)] : n;
    b.incoming_start[std::size_t(blk)] =
        int(std::lower_bound(b.incoming.begin(), b.incoming.end(), std::pair<int, int>(lo, -1)) -
            b.incoming.begin());
  }
  pairs_->resize_cross(std::size_t(cross));
}

}  // namespace scincus::dem
