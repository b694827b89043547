#include "tracking/linking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace scincus::tracking {

void validate(const LinkingOptions& o) {
  if (!(o.gate_px >= 0)) {
    throw core::InputError("", "gate_px", core::format_value(o.gate_px), ">= 0");
  }
  if (!(o.gate_growth_px >= 0)) {
    throw core::InputError("", "gate_growth_px", core::format_value(o.gate_growth_px), ">= 0");
  }
  if (o.max_gap_frames < 0) {
    throw core::InputError("", "max_gap_frames", std::to_string(o.max_gap_frames), ">= 0");
  }
}

std::vector<int> solve_assignment(const Eigen::MatrixXd& cost, double forbidden) {
  // Hungarian method with potentials (Kuhn–Munkres, O(n² m)) on a square-padded problem: every row
  // also gets a private "unassigned" column costing `forbidden`, so the solution is always
  // feasible and a real pair is only chosen when it beats leaving the row alone.
  const int rows = int(cost.rows()), cols = int(cost.cols());
  const int n = rows, m = cols + rows;
  if (rows == 0) return {};
  const double inf = std::numeric_limits<double>::infinity();
  auto a = [&](int i, int j) -> double {  // 1-based
    if (j <= cols) return std::min(cost(i - 1, j - 1), forbidden * 1.000001 + 1.0);
    return j - cols == i ? forbidden : forbidden * 2.0 + 2.0;
  };
  std::vector<double> u(std::size_t(n) + 1, 0.0), v(std::size_t(m) + 1, 0.0);
  std::vector<int> p(std::size_t(m) + 1, 0), way(std::size_t(m) + 1, 0);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(std::size_t(m) + 1, inf);
    std::vector<char> used(std::size_t(m) + 1, 0);
    do {
      used[std::size_t(j0)] = 1;
      const int i0 = p[std::size_t(j0)];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[std::size_t(j)]) continue;
        const double cur = a(i0, j) - u[std::size_t(i0)] - v[std::size_t(j)];
        if (cur < minv[std::size_t(j)]) minv[std::size_t(j)] = cur, way[std::size_t(j)] = j0;
        if (minv[std::size_t(j)] < delta) delta = minv[std::size_t(j)], j1 = j;
      }
      for (int j = 0; j <= m; ++j) {
        if (used[std::size_t(j)]) {
          u[std::size_t(p[std::size_t(j)])] += delta;
          v[std::size_t(j)] -= delta;
        } else {
          minv[std::size_t(j)] -= delta;
        }
      }
      j0 = j1;
    } while (p[std::size_t(j0)] != 0);
    do {
      const int j1 = way[std::size_t(j0)];
      p[std::size_t(j0)] = p[std::size_t(j1)];
      j0 = j1;
    } while (j0);
  }
  std::vector<int> assignment(std::size_t(rows), -1);
  for (int j = 1; j <= cols; ++j) {
    const int i = p[std::size_t(j)];
    if (i > 0 && cost(i - 1, j - 1) < forbidden) assignment[std::size_t(i - 1)] = j - 1;
  }
  return assignment;
}

Linker::Linker(const std::vector<Eigen::Vector2d>& initial, int first_frame, double gate_px,
               const LinkingOptions& options)
    : gate_px_(gate_px), options_(options) {
  validate(options_);
  for (const auto& p : initial) {
    Track track;
    track.last = p;
    track.last_frame = first_frame;
    tracks_.push_back(track);
  }
}

Eigen::Vector2d Linker::predict(int index, int frame) const {
  const Track& track = tracks_[std::size_t(index)];
  const int gap = frame - track.last_frame;
  if (!track.has_velocity || gap > options_.max_gap_frames) return track.last;
  return track.last + track.velocity * gap;
}

std::vector<int> Linker::link(int frame, const std::vector<Detection>& detections) {
  const int n = tracks(), m = int(detections.size());
  // Cost: squared distance over the squared gate, so `forbidden` = 1 is the gate for every track.
  Eigen::MatrixXd cost(n, m);
  for (int i = 0; i < n; ++i) {
    const Track& track = tracks_[std::size_t(i)];
    const int missing = std::min(frame - track.last_frame - 1, 4 * options_.max_gap_frames);
    const double gate = gate_px_ + options_.gate_growth_px * std::max(0, missing);
    const Eigen::Vector2d p = predict(i, frame);
    for (int j = 0; j < m; ++j) {
      const Eigen::Vector2d d(detections[std::size_t(j)].x_px - p.x(),
                              detections[std::size_t(j)].y_px - p.y());
      cost(i, j) = d.squaredNorm() / (gate * gate);
    }
  }
  const std::vector<int> assignment = solve_assignment(cost, 1.0);
  for (int i = 0; i < n; ++i) {
    const int j = assignment[std::size_t(i)];
    if (j < 0) continue;
    Track& track = tracks_[std::size_t(i)];
    const Eigen::Vector2d p(detections[std::size_t(j)].x_px, detections[std::size_t(j)].y_px);
    const int gap = frame - track.last_frame;
    if (gap > options_.max_gap_frames + 1) {
      ++identity_breaks_;
      track.has_velocity = false;  // the old velocity says nothing after a long absence
    } else {
      if (gap > 1) ++gaps_closed_;
      const Eigen::Vector2d velocity = (p - track.last) / double(gap);
      // Light smoothing: detection noise would otherwise feed straight into the prediction.
      track.velocity = track.has_velocity ? 0.3 * track.velocity + 0.7 * velocity : velocity;
      track.has_velocity = true;
    }
    track.last = p;
    track.last_frame = frame;
  }
  return assignment;
}

}  // namespace scincus::tracking
