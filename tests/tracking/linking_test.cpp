// Linking and body ordering on constructed detections (ground truth by construction).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <random>

#include "tracking/body_ordering.hpp"
#include "tracking/linking.hpp"

namespace scincus::tracking {
namespace {

Detection at(double x, double y) {
  Detection d;
  d.x_px = x;
  d.y_px = y;
  d.snr = 20;
  d.quality = 0.9f;
  return d;
}

TEST(Assignment, MatchesBruteForceOnRandomProblems) {
  // Reference: exhaustive search over all injective partial assignments.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.6);
  for (int trial = 0; trial < 200; ++trial) {
    const int rows = 1 + trial % 4, cols = trial % 5;
    Eigen::MatrixXd cost(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) cost(i, j) = u(rng);
    const double forbidden = 1.0;
    auto total = [&](const std::vector<int>& a) {
      double sum = 0;
      for (int i = 0; i < rows; ++i)
        sum += a[std::size_t(i)] < 0 ? forbidden : cost(i, a[std::size_t(i)]);
      return sum;
    };
    // Brute force: each row picks a column or nothing, columns distinct, pairs under `forbidden`.
    double best = 1e18;
    std::vector<int> pick(std::size_t(rows), -1);
    std::function<void(int, std::vector<char>&)> search = [&](int i, std::vector<char>& used) {
      if (i == rows) {
        best = std::min(best, total(pick));
        return;
      }
      pick[std::size_t(i)] = -1;
      search(i + 1, used);
      for (int j = 0; j < cols; ++j) {
        if (used[std::size_t(j)] || cost(i, j) >= forbidden) continue;
        used[std::size_t(j)] = 1;
        pick[std::size_t(i)] = j;
        search(i + 1, used);
        used[std::size_t(j)] = 0;
      }
      pick[std::size_t(i)] = -1;
    };
    std::vector<char> used(std::size_t(cols), 0);
    search(0, used);
    const auto a = solve_assignment(cost, forbidden);
    EXPECT_NEAR(total(a), best, 1e-9) << "trial " << trial;
    for (int i = 0; i < rows; ++i) {
      if (a[std::size_t(i)] >= 0) {
        EXPECT_LT(cost(i, a[std::size_t(i)]), forbidden);
      }
    }
  }
}

// Two markers on crossing-free paths that come within 1.1 diameters (6.6 px) for ten frames, with
// lateral oscillation; detections shuffled each frame.
TEST(Linker, KeepsIdentityThroughNearContact) {
  const double diameter = 6.0;
  std::vector<Eigen::Vector2d> start = {{50, 40}, {50, 60}};
  Linker linker(start, 0, diameter, LinkingOptions{});
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.15);
  for (int k = 1; k < 80; ++k) {
    const double approach = 10.0 - 6.7 * std::exp(-std::pow((k - 40) / 8.0, 2));  // half-gap
    const double x = 50 + 0.8 * k;
    std::vector<Detection> d = {at(x + noise(rng), 50 - approach + noise(rng)),
                                at(x + noise(rng), 50 + approach + noise(rng))};
    const bool swap = k % 2;
    if (swap) std::swap(d[0], d[1]);
    const auto a = linker.link(k, d);
    ASSERT_EQ(a[0], swap ? 1 : 0) << "frame " << k;
    ASSERT_EQ(a[1], swap ? 0 : 1) << "frame " << k;
  }
  EXPECT_EQ(linker.identity_breaks(), 0);
}

TEST(Linker, ClosesAFiveFrameGapWithTheRightIdentity) {
  // Three markers 15 px apart moving diagonally; the middle one vanishes for frames 20–24.
  std::vector<Eigen::Vector2d> start = {{20, 20}, {35, 20}, {50, 20}};
  Linker linker(start, 0, 6.0, LinkingOptions{});
  for (int k = 1; k < 50; ++k) {
    std::vector<Detection> d;
    for (int j = 0; j < 3; ++j) {
      if (j == 1 && k >= 20 && k < 25) continue;
      d.push_back(at(20 + 15 * j + 1.2 * k, 20 + 0.7 * k + 2.0 * std::sin(0.2 * k + j)));
    }
    const auto a = linker.link(k, d);
    if (k >= 20 && k < 25) {
      EXPECT_EQ(a[1], -1);
      EXPECT_EQ(a[0], 0);
      EXPECT_EQ(a[2], 1);
    } else {
      EXPECT_EQ(a[0], 0);
      EXPECT_EQ(a[1], 1) << "frame " << k;
      EXPECT_EQ(a[2], 2);
    }
  }
  EXPECT_EQ(linker.gaps_closed(), 1);
  EXPECT_EQ(linker.identity_breaks(), 0);
}

TEST(Linker, MarkerLeavingTheImageStaysMissingAndOthersAreUnaffected) {
  std::vector<Eigen::Vector2d> start = {{180, 50}, {160, 50}};
  Linker linker(start, 0, 6.0, LinkingOptions{});
  for (int k = 1; k < 40; ++k) {
    std::vector<Detection> d;
    const double x0 = 180 + 1.5 * k, x1 = 160 + 1.5 * k;
    if (x0 < 200) d.push_back(at(x0, 50));  // a 200 px wide image
    if (x1 < 200) d.push_back(at(x1, 50));
    const auto a = linker.link(k, d);
    EXPECT_EQ(a[0], x0 < 200 ? 0 : -1) << k;
    EXPECT_EQ(a[1], x1 < 200 ? (x0 < 200 ? 1 : 0) : -1) << k;
  }
}

TEST(Linker, DetectionsFarFromEveryTrackAreNeverLinked) {
  // A frame of pure noise: candidates scattered over the image, none near a prediction.
  std::vector<Eigen::Vector2d> start = {{100, 100}, {120, 100}};
  Linker linker(start, 0, 6.0, LinkingOptions{});
  linker.link(1, {at(100.5, 100.2), at(120.4, 100.1)});
  const auto a = linker.link(2, {at(10, 10), at(200, 30), at(60, 150), at(140, 180)});
  EXPECT_EQ(a[0], -1);
  EXPECT_EQ(a[1], -1);
  const auto b = linker.link(3, {at(121.3, 100.3), at(101.4, 100.5)});
  EXPECT_EQ(b[0], 1);
  EXPECT_EQ(b[1], 0);
}

TEST(BodyOrdering, ChainAlongASineIsRecoveredFromShuffledPoints) {
  // Points along y = 20 sin(2π x / 150), 16 px apart in x, shuffled.
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 10; ++i) {
    const double x = 16.0 * i;
    points.emplace_back(x, 20 * std::sin(2 * M_PI * x / 150));
  }
  std::vector<int> shuffle(10);
  std::iota(shuffle.begin(), shuffle.end(), 0);
  std::mt19937 rng(4);
  std::shuffle(shuffle.begin(), shuffle.end(), rng);
  std::vector<Eigen::Vector2d> shuffled;
  for (int i : shuffle) shuffled.push_back(points[std::size_t(i)]);
  const auto order = chain_order(shuffled);
  ASSERT_EQ(order.size(), 10u);
  std::vector<int> recovered;
  for (int i : order) recovered.push_back(shuffle[std::size_t(i)]);
  if (recovered.front() != 0) std::reverse(recovered.begin(), recovered.end());
  for (int i = 0; i < 10; ++i) EXPECT_EQ(recovered[std::size_t(i)], i);
}

TEST(BodyOrdering, SnoutIsTheEndAheadAlongTheMotion) {
  PixelTracks tracks;
  tracks.resize(20, 3);
  for (int k = 0; k < 20; ++k) {
    for (int j = 0; j < 3; ++j) {
      // Moving toward −x with marker 2 in front: the snout is the last column.
      tracks.x_px(k, j) = 100 - 2.0 * k - 10 * j;
      tracks.y_px(k, j) = 50 + j;
      tracks.quality(k, j) = float(j) / 10;
    }
  }
  EXPECT_EQ(snout_side(tracks), -1);
  ASSERT_TRUE(order_snout_to_tail(tracks));
  EXPECT_DOUBLE_EQ(tracks.x_px(0, 0), 80);
  EXPECT_FLOAT_EQ(tracks.quality(0, 0), 0.2f);
  EXPECT_EQ(snout_side(tracks), 1);
  // Stationary markers: the snout cannot be told.
  PixelTracks still;
  still.resize(5, 2);
  still.x_px.setConstant(10);
  still.y_px.setConstant(10);
  EXPECT_FALSE(snout_side(still).has_value());
}

}  // namespace
}  // namespace scincus::tracking
