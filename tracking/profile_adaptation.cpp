// marker_profile auto: the edge blur of the disc spot, estimated from the frames.
//
// For each trial blur s on a grid, every confident detection is fitted with the disc of the
// given diameter blurred by s (plane + spot + its derivatives, the position iterated to the
// least-squares optimum, as the model method does) and the residual sums of squares are pooled
// over detections (and frames). The blur of the least pooled residual, refined by a parabola
// through the grid's minimum and its neighbours, is the maximum-likelihood edge blur under the
// model's white pixel noise; the profile is then fixed to it (or to the Gaussian spot, for blurs
// above kMaxBlurOfRadius of the radius, see below).
#include <algorithm>
#include <cmath>

#include "tracking/marker_detection.hpp"

namespace scincus::tracking {
namespace {

constexpr double kFirstBlurPx = 0.3, kBlurStepPx = 0.1;  // the grid of trial edge blurs, px
constexpr int kBlurs = 28;                               // 0.3 … 3.0 px
constexpr int kEnoughDetections = 6;
constexpr double kMaxBlurOfRadius = 0.35;  // blurrier discs: the Gaussian spot (see below) //
                                           // pooled before the profile is fixed
// Confident: clearly a marker, so that its shape, not the noise or a neighbour, sets the fit.
constexpr double kMinLikeness = 0.7, kMinSignificance = 10.0;

double trial_blur(int i) {
  return kFirstBlurPx + kBlurStepPx * i;
}

}  // namespace

bool MarkerDetector::adapt_profile(const PreparedFrame& frame,
                                   const std::vector<Detection>& detections) {
  if (!needs_profile()) return false;
  const double radius = 0.5 * options_.marker_diameter_px;
  std::vector<SpotProfile> trials;
  trials.reserve(kBlurs);
  for (int i = 0; i < kBlurs; ++i) trials.emplace_back(radius, trial_blur(i), profile_reach_px());
  blur_evidence_.resize(kBlurs, 0.0);
  std::vector<double> residuals(kBlurs);
  for (const auto& d : detections) {
    if (d.likeness < kMinLikeness || d.significance < kMinSignificance) continue;
    bool fitted = true;
    for (int i = 0; i < kBlurs && fitted; ++i) {
      double x = d.x_px, y = d.y_px;
      fitted = fit_position(frame, &trials[std::size_t(i)], x, y, &residuals[std::size_t(i)]);
    }
    if (!fitted) continue;  // some trial spot wandered off: the detection says little
    for (int i = 0; i < kBlurs; ++i) blur_evidence_[std::size_t(i)] += residuals[std::size_t(i)];
    ++blur_detections_;
  }
  if (blur_detections_ < kEnoughDetections) return false;
  const auto best =
      int(std::min_element(blur_evidence_.begin(), blur_evidence_.end()) - blur_evidence_.begin());
  double blur = trial_blur(best);
  if (best > 0 && best + 1 < kBlurs) {
    const double a = blur_evidence_[std::size_t(best - 1)], b = blur_evidence_[std::size_t(best)],
                 c = blur_evidence_[std::size_t(best + 1)];
    const double curvature = a - 2 * b + c;
    if (curvature > 0) blur += kBlurStepPx * std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5);
  }
  fitted_edge_blur_px_ = blur;
  profile_fixed_ = true;
  // A disc blurred by more than kMaxBlurOfRadius of its radius has lost its flat top: a rounded
  // blob (an image intensifier's small beads), on which the Gaussian spot of marker_sigma()
  // serves better, although the disc fits its pixels better. Measured on the real pig videos
  // (docs/tracking.md): fitted blurs of 0.39–0.83 radii, where the fitted disc lands 0.001–0.02 px
  // further from XMALab's points than the Gaussian (a blurrier disc further still); the sharp
  // discs of the bench fit 0.24–0.31 radii.
  if (blur <= kMaxBlurOfRadius * radius) {
    position_profile_.emplace(radius, blur, profile_reach_px());
  }
  return true;
}

}  // namespace scincus::tracking
