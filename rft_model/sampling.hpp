#pragma once
// The undulating body sampled once per solve: every quadrature node and element boundary at every
// phase, body frame, from core::BodyWave. Nothing here depends on the rigid-body unknowns (surge,
// sway, yaw rate), so the root finders only ever add them to these fixed arrays.
#include <vector>

#include <Eigen/Core>

#include "rft_model/body.hpp"

namespace scincus::rft {

struct SamplingOptions {
  int elements = 32;
  int gauss_points = 2;
  int phases = 64;
  std::vector<double> boundaries_s;  // extra element boundaries (the requested positions), m
};

// One point of the body at one phase: position, body-frame velocity, headward tangent (c, sn).
struct BodyPoint {
  double x, y, vx, vy, c, sn;
};

// Nodes are stored phase-major as separate arrays (index j·nodes + i), so the force kernel runs
// over contiguous memory; positions are relative to the phase's area centroid (the moment
// reference of the recoil balance).
struct Sampling {
  int phases = 0, nodes = 0, boundaries = 0, gauss_points = 0;
  double period_s = 0.0, arc_speed_m_s = 0.0, lambda_m = 0.0, wave_speed_m_s = 0.0;
  double sigma_max_convex_left = 0.0;  // curve arc at which the left side is maximally convex
  double total_area_m2 = 0.0;
  std::vector<double> node_s, boundary_s;
  std::vector<double> area;                   // per node: Gauss weight × width, m²
  std::vector<double> dx, dy, vx, vy, c, sn;  // phases × nodes
  std::vector<Eigen::Vector2d> bound;         // phases × boundaries, relative to the centroid
  std::vector<BodyPoint> head;                // per phase: the snout, relative to the centroid
  std::vector<Eigen::Vector2d> centroid;      // per phase, body frame
};

Sampling sample_wave(const Body& body, const WaveSpec& wave, const SamplingOptions& options);

// The sampled body at (s, t), body frame, as the solve sees it (tabulated inverse of BodyWave's
// arc-length map; exposed so tests can compare it with core::BodyWave).
struct BodySample {
  double x_m, y_m, vx_m_s, vy_m_s, tangent_angle_rad;
};
BodySample sample_body(const Body& body, const WaveSpec& wave, double s_m, double t_s);

}  // namespace scincus::rft
