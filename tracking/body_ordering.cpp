#include "tracking/body_ordering.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace scincus::tracking {

std::vector<int> chain_order(const std::vector<Eigen::Vector2d>& points) {
  const int n = int(points.size());
  if (n <= 2) {
    std::vector<int> order(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) order[std::size_t(i)] = i;
    return order;
  }
  auto dist = [&](int a, int b) {
    return (points[std::size_t(a)] - points[std::size_t(b)]).norm();
  };
  // Prim's minimum spanning tree, O(n²) (n is a handful of markers).
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<int>> adjacent(static_cast<std::size_t>(n));
  std::vector<double> best(static_cast<std::size_t>(n), inf);
  std::vector<int> parent(static_cast<std::size_t>(n), -1);
  std::vector<char> in_tree(static_cast<std::size_t>(n), 0);
  best[0] = 0;
  for (int step = 0; step < n; ++step) {
    int u = -1;
    for (int i = 0; i < n; ++i) {
      if (!in_tree[std::size_t(i)] && (u < 0 || best[std::size_t(i)] < best[std::size_t(u)])) u = i;
    }
    in_tree[std::size_t(u)] = 1;
    if (parent[std::size_t(u)] >= 0) {
      adjacent[std::size_t(u)].push_back(parent[std::size_t(u)]);
      adjacent[std::size_t(parent[std::size_t(u)])].push_back(u);
    }
    for (int i = 0; i < n; ++i) {
      if (!in_tree[std::size_t(i)] && dist(u, i) < best[std::size_t(i)]) {
        best[std::size_t(i)] = dist(u, i);
        parent[std::size_t(i)] = u;
      }
    }
  }
  // Longest path of the tree: farthest node from any node, then farthest from that one.
  auto farthest = [&](int start, std::vector<int>& from) {
    std::vector<double> d(static_cast<std::size_t>(n), -1.0);
    from.assign(std::size_t(n), -1);
    std::vector<int> stack = {start};
    d[std::size_t(start)] = 0;
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      for (int w : adjacent[std::size_t(u)]) {
        if (d[std::size_t(w)] >= 0) continue;
        d[std::size_t(w)] = d[std::size_t(u)] + dist(u, w);
        from[std::size_t(w)] = u;
        stack.push_back(w);
      }
    }
    return int(std::max_element(d.begin(), d.end()) - d.begin());
  };
  std::vector<int> from;
  const int end_a = farthest(0, from);
  const int end_b = farthest(end_a, from);
  std::vector<int> chain;
  for (int u = end_b; u >= 0; u = from[std::size_t(u)]) chain.push_back(u);
  std::vector<char> on_chain(static_cast<std::size_t>(n), 0);
  for (int u : chain) on_chain[std::size_t(u)] = 1;
  // Cheapest insertion of the markers off the path (branches of the tree).
  for (int u = 0; u < n; ++u) {
    if (on_chain[std::size_t(u)]) continue;
    double best_increase = dist(u, chain.front());
    std::size_t at = 0;
    if (dist(u, chain.back()) < best_increase)
      best_increase = dist(u, chain.back()), at = chain.size();
    for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
      const double increase =
          dist(chain[k], u) + dist(u, chain[k + 1]) - dist(chain[k], chain[k + 1]);
      if (increase < best_increase) best_increase = increase, at = k + 1;
    }
    chain.insert(chain.begin() + std::ptrdiff_t(at), u);
    on_chain[std::size_t(u)] = 1;
  }
  return chain;
}

std::optional<int> snout_side(const PixelTracks& tracks, double min_travel_px) {
  const int frames = tracks.frames(), n = tracks.markers();
  if (frames < 2 || n < 2) return std::nullopt;
  // Mean displacement: each marker's last minus first present position, averaged.
  Eigen::Vector2d travel = Eigen::Vector2d::Zero();
  int counted = 0;
  for (int j = 0; j < n; ++j) {
    int first = -1, last = -1;
    for (int k = 0; k < frames; ++k) {
      if (std::isfinite(tracks.x_px(k, j))) {
        if (first < 0) first = k;
        last = k;
      }
    }
    if (first < 0 || last == first) continue;
    travel += Eigen::Vector2d(tracks.x_px(last, j) - tracks.x_px(first, j),
                              tracks.y_px(last, j) - tracks.y_px(first, j));
    ++counted;
  }
  if (counted == 0) return std::nullopt;
  travel /= counted;
  if (travel.norm() < min_travel_px) return std::nullopt;
  // Lead of the first marker over the last, along the travel, averaged over frames.
  double lead = 0;
  int frames_used = 0;
  for (int k = 0; k < frames; ++k) {
    if (!std::isfinite(tracks.x_px(k, 0)) || !std::isfinite(tracks.x_px(k, n - 1))) continue;
    lead += (tracks.x_px(k, 0) - tracks.x_px(k, n - 1)) * travel.x() +
            (tracks.y_px(k, 0) - tracks.y_px(k, n - 1)) * travel.y();
    ++frames_used;
  }
  if (frames_used == 0 || lead == 0) return std::nullopt;
  return lead > 0 ? 1 : -1;
}

bool order_snout_to_tail(PixelTracks& tracks, double min_travel_px) {
  const auto side = snout_side(tracks, min_travel_px);
  if (!side) return false;
  if (*side < 0) {
    tracks.x_px = tracks.x_px.rowwise().reverse().eval();
    tracks.y_px = tracks.y_px.rowwise().reverse().eval();
    tracks.quality = tracks.quality.rowwise().reverse().eval();
  }
  return true;
}

}  // namespace scincus::tracking
