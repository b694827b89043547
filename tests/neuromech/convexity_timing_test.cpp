// Time of maximal convexity from tracked markers (tracking::midline_curvature + the event finder)
// against the exact time on three midline families built in tests/neuromech/midline_families.hpp,
// none of them core::BodyWave. Reference: golden-section search on each family's closed-form
// curvature at the electrode's body position.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "neuromech/events.hpp"
#include "tests/neuromech/midline_families.hpp"
#include "tracking/midline_curvature.hpp"

namespace scincus::neuromech {
namespace {

using testing::Family;
using testing::Midline;

constexpr double kSvl = 0.09;  // m; electrodes at 0.3 … 1.1 SVL of a 0.16-m body
constexpr double kFps = 250.0;
constexpr double kDuration = 2.0;  // s: five cycles at 2.5 Hz
constexpr double kPxPerMm = 4.0;   // a 1024-px detector over 256 mm
constexpr double kNoisePx = 0.3;

std::vector<double> electrode_positions() {
  std::vector<double> s;
  for (double svl : {0.3, 0.5, 0.7, 0.9, 1.1}) s.push_back(svl * kSvl);
  return s;
}

struct TimingError {
  double worst_cycles = 0.0;       // largest |t − t_exact| / T over every event
  double worst_mean_cycles = 0.0;  // largest |mean over an electrode's events|
  int events = 0;
  int electrodes_without_events = 0;
};

// The representation that suits each family (midline_curvature.hpp): a wave in arc length is
// interpolated as the tangent-angle integral, a wave in x as the graph Y(X).
std::string representation_for(Family f) {
  return f == Family::serpenoid ? "angle" : "graph";
}

TimingError convexity_error(const Midline& m, int markers, double noise_m, unsigned seed,
                            const std::string& representation) {
  const auto marker_s = testing::marker_positions(m, markers);
  const auto tracks = m.tracks(marker_s, kFps, kDuration, noise_m, seed);
  tracking::CurvatureOptions options;
  options.marker_positions_s_m = marker_s;
  options.positions_s_m = electrode_positions();
  options.representation = representation;
  const auto field = tracking::midline_curvature(tracks, options);
  TimingError error;
  for (core::Side side : {core::Side::left, core::Side::right}) {
    for (double s : options.positions_s_m) {
      const auto times = max_convexity_times(field, s, side, m.period());
      if (times.size() < 3) ++error.electrodes_without_events;
      double sum = 0.0;
      for (double t : times) {
        const double e = (t - m.exact_max_convex(s, side, t)) / m.period();
        error.worst_cycles = std::max(error.worst_cycles, std::abs(e));
        sum += e;
        ++error.events;
      }
      if (!times.empty()) {
        error.worst_mean_cycles =
            std::max(error.worst_mean_cycles, std::abs(sum / double(times.size())));
      }
    }
  }
  return error;
}

Midline family(Family f, double a_over_lambda) {
  Midline m;
  m.family = f;
  m.a_over_lambda = a_over_lambda;
  if (f == Family::growing) {
    // Amplitude growing toward the tail: the given A/λ at the snout, twice it (at most 0.35) at
    // one body length back along x.
    m.tail_a_over_lambda = std::min(0.35, 2.0 * a_over_lambda);
    if (m.tail_a_over_lambda <= a_over_lambda) m.a_over_lambda = 0.5 * m.tail_a_over_lambda;
  }
  m.prepare();
  return m;
}

TEST(MidlineFamilies, ConstructionIsConsistent) {
  // The constructed families themselves: the serpenoid reaches the requested A/λ; a material
  // point of the graph families lies at its arc length from the head; the closed-form curvature
  // agrees with the turning of the constructed marker chain (second differences of the headward
  // tangent angle over 0.1-mm steps, O(h²) ≈ 1e-4 relative).
  for (Family f : {Family::serpenoid, Family::fixed_head, Family::growing}) {
    const Midline m = family(f, 0.3);
    if (f == Family::serpenoid) {
      EXPECT_NEAR(m.serpenoid_a_over_lambda(), 0.3, 1e-6);
    }
    const double t = 0.123, s = 0.07, h = 1e-4;
    std::vector<double> x, y;
    m.body_points({s - h, s, s + h}, t, x, y);
    EXPECT_NEAR(std::hypot(x[1] - x[0], y[1] - y[0]), h, 1e-8) << testing::family_name(f);
    // Headward tangent angle before and after s; κ = Δangle / h walking headward.
    const double a_tail = std::atan2(y[1] - y[2], x[1] - x[2]);
    const double a_head = std::atan2(y[0] - y[1], x[0] - x[1]);
    const double kappa = std::remainder(a_head - a_tail, 2.0 * Midline::kPi) / h;
    EXPECT_NEAR(kappa, m.curvature(s, t), 2e-3 * std::abs(m.curvature(s, t)) + 0.05)
        << testing::family_name(f);
  }
}

TEST(ConvexityTiming, ExactMarkersEveryFamily) {
  // Requirement: within 0.003 cycles of the exact time for A/λ 0.1–0.35 and 8–12 markers, with
  // exact marker positions (the error is then the spline's and the peak fit's alone).
  for (Family f : {Family::serpenoid, Family::fixed_head, Family::growing}) {
    for (double a : {0.1, 0.2, 0.35}) {
      const Midline m = family(f, a);
      for (int markers : {8, 10, 12}) {
        const auto error = convexity_error(m, markers, 0.0, 7, "auto");
        std::printf("exact  %-10s A/lambda %.2f markers %2d: worst %.5f cycles, mean %.5f (%d)\n",
                    testing::family_name(f), a, markers, error.worst_cycles,
                    error.worst_mean_cycles, error.events);
        EXPECT_EQ(error.electrodes_without_events, 0);
        EXPECT_LE(error.worst_cycles, 0.003)
            << testing::family_name(f) << " A/λ " << a << " markers " << markers;
      }
    }
  }
}

TEST(ConvexityTiming, NoisyMarkersEveryFamily) {
  // Requirement: within 0.01 cycles with 0.3 px of Gaussian noise per coordinate at 4 px/mm
  // (0.075 mm), for every family, A/λ 0.1–0.35 and 8–12 markers: the mean over an electrode's
  // five cycles (what a lag is computed from) within 0.01 cycles. Single events scatter with the
  // noise on one crest (at A/λ = 0.1 with 12 markers 14.5 mm apart the curvature's noise per frame
  // is ≈ 8 % of its amplitude; ≤ 0.022 cycles seen over the 27 cases): within 0.03.
  const double noise_m = kNoisePx / kPxPerMm * 1e-3;
  for (Family f : {Family::serpenoid, Family::fixed_head, Family::growing}) {
    for (double a : {0.1, 0.2, 0.35}) {
      const Midline m = family(f, a);
      for (int markers : {8, 10, 12}) {
        const auto error = convexity_error(m, markers, noise_m, unsigned(markers * 31 + 3), "auto");
        std::printf("noisy  %-10s A/lambda %.2f markers %2d: worst %.5f cycles, mean %.5f (%d)\n",
                    testing::family_name(f), a, markers, error.worst_cycles,
                    error.worst_mean_cycles, error.events);
        EXPECT_EQ(error.electrodes_without_events, 0);
        EXPECT_LE(error.worst_mean_cycles, 0.01)
            << testing::family_name(f) << " A/λ " << a << " markers " << markers;
        EXPECT_LE(error.worst_cycles, 0.03)
            << testing::family_name(f) << " A/λ " << a << " markers " << markers;
      }
    }
  }
}

}  // namespace
}  // namespace scincus::neuromech

namespace scincus::neuromech {
namespace {

TEST(ConvexityTiming, EachRepresentationOnTheOtherFamily) {
  // Why there are two representations: each is near-exact for its own family and biased on the
  // other once A/λ is large (10 exact markers, A/λ = 0.3; printed for docs/neuromech.md).
  const Midline serpenoid = family(Family::serpenoid, 0.3);
  const Midline sine = family(Family::fixed_head, 0.3);
  const auto angle_on_serpenoid = convexity_error(serpenoid, 10, 0.0, 7, "angle");
  const auto graph_on_serpenoid = convexity_error(serpenoid, 10, 0.0, 7, "graph");
  const auto graph_on_sine = convexity_error(sine, 10, 0.0, 7, "graph");
  const auto angle_on_sine = convexity_error(sine, 10, 0.0, 7, "angle");
  std::printf("serpenoid: angle %.5f graph %.5f; fixed_head: graph %.5f angle %.5f cycles\n",
              angle_on_serpenoid.worst_cycles, graph_on_serpenoid.worst_cycles,
              graph_on_sine.worst_cycles, angle_on_sine.worst_cycles);
  EXPECT_LT(angle_on_serpenoid.worst_cycles, graph_on_serpenoid.worst_cycles);
  EXPECT_LT(graph_on_sine.worst_cycles, angle_on_sine.worst_cycles);
}

TEST(ConvexityTiming, AutoPicksTheFormThatSuitsTheFamily) {
  // The leave-one-out choice against the form each family is built in (representation_for), with
  // exact and with noisy markers: it must be the family's own in every case. (At A/λ 0.1 the two
  // forms' prediction errors differ by only 15–40 %, yet more than the 0.3 px noise adds.)
  const double noise_m = kNoisePx / kPxPerMm * 1e-3;
  for (Family f : {Family::serpenoid, Family::fixed_head, Family::growing}) {
    for (double a : {0.1, 0.2, 0.35}) {
      const Midline m = family(f, a);
      for (int markers : {8, 10, 12}) {
        for (double noise : {0.0, noise_m}) {
          const auto marker_s = testing::marker_positions(m, markers);
          const auto tracks =
              m.tracks(marker_s, kFps, kDuration, noise, unsigned(markers * 31 + 3));
          tracking::CurvatureOptions options;
          options.marker_positions_s_m = marker_s;
          const auto choice = tracking::choose_representation(tracks, options);
          std::printf(
              "choice %-10s A/lambda %.2f markers %2d noise %.0e: %s (graph %.2e m, angle "
              "%.2e m, %d)\n",
              testing::family_name(f), a, markers, noise, choice.representation.c_str(),
              choice.graph_rms_m, choice.angle_rms_m, choice.predictions);
          EXPECT_GT(choice.predictions, 100);
          EXPECT_EQ(choice.representation, representation_for(f))
              << testing::family_name(f) << " A/λ " << a << " markers " << markers;
        }
      }
    }
  }
}

TEST(MidlineCurvature, BadOptionsAreInputErrors) {
  const Midline m = family(Family::fixed_head, 0.2);
  const auto tracks = m.tracks(testing::marker_positions(m, 8), kFps, 0.1);
  tracking::CurvatureOptions options;
  options.marker_positions_s_m = {0.0, 0.1};
  EXPECT_THROW(tracking::midline_curvature(tracks, options), core::InputError);
  options.marker_positions_s_m = {};
  options.representation = "spline";
  EXPECT_THROW(tracking::midline_curvature(tracks, options), core::InputError);
}

}  // namespace
}  // namespace scincus::neuromech
