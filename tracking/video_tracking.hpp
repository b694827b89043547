#pragma once
// x-ray video to marker tracks in pixels: detection and localization in every frame
// (marker_detection.hpp), linking with identity (linking.hpp), snout-to-tail order
// (body_ordering.hpp).
//
// Start: the first of the first search_frames frames that shows the requested number of markers
// (or, with markers = 0, the median over those frames of the count of strong detections: within
// 0.6 of the strongest ones, since markers share a size and material) starts one track per marker,
// its
// strongest detections, in chain order. Frames before it are missing. At the end, the columns are
// flipped if the motion shows the snout at the other end.
//
// After the start, each track searches near its prediction (MarkerDetector::search_near within
// its gate, in a frame prepared without the full-frame candidate search: prepare_windows) and
// takes the strongest marker-like spot there (the likeness and significance detect() demands).
// A frame where some track finds none of its own (a lost marker, two merging, one leaving the
// field) is detected in full and linked from that, as is every 50th frame; unlinked_per_frame
// counts over those frames.
//
// Field of view (field_of_view.hpp): found on the first frame (or the user's mask or polygon);
// markers are searched only inside it.
//
// Honest failure: when no searched frame shows the requested number of marker-like detections,
// tracking starts from the frame that shows the most, with that many tracks (never topped up
// with weaker, non-marker-like candidates); detected_fraction counts against the number
// requested, and a warning names the markers not found and, per marker, the frames it is
// missing from. With strict, any marker missing from any frame is an InputError instead.
//
// Seeded (seeds_px given, e.g. a digitizer's first-frame points): one track per seed from frame 0,
// in the seeds' order (kept: no chain or snout ordering). In every frame each track searches the
// band-pass near its prediction (MarkerDetector::search_near, radius = the gate) and the joint
// assignment settles conflicts; no full-frame candidate list is needed, so unrelated dark
// structures (bone, teeth) never compete, and frames other than every 50th are prepared for the
// windows only (prepare_windows).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/termination.hpp"
#include "tracking/field_of_view.hpp"
#include "tracking/linking.hpp"
#include "tracking/marker_detection.hpp"
#include "tracking/pixel_tracks.hpp"
#include "tracking/video_input.hpp"

namespace scincus::tracking {

struct VideoTrackingOptions {
  int markers = 0;         // 0: as many as the first frames show
  int search_frames = 10;  // frames searched for the initial markers
  // First-frame positions, px (empty: find the markers). Not a setting: stored with the tracks.
  std::vector<Eigen::Vector2d> seeds_px;
  double seed_min_snr = 3.0;  // seeded search: weakest band-pass peak accepted, noise SDs
  bool strict = false;        // a requested marker missing from any frame is an error
  FieldOfViewOptions field;
  std::string field_mask;     // user mask image (non-zero inside); empty: automatic
  std::string field_polygon;  // user polygon "x1 y1 x2 y2 ...", px; empty: automatic
  DetectionOptions detection;
  LinkingOptions linking;

  template <class V>
  void visit(V& v) {
    v("markers", markers, "markers to track (0 = as many as the first frames show)");
    v("search_frames", search_frames, "frames searched for the initial markers");
    v("seed_min_snr", seed_min_snr, "seeded tracking: weakest peak accepted, noise SDs");
    v("strict", strict, "a requested marker missing from any frame is an error");
    field.visit(v);
    v("field_mask", field_mask, "user field-of-view mask image (empty = automatic)");
    v("field_polygon", field_polygon, "user field-of-view polygon, px (empty = automatic)");
    detection.visit(v);
    linking.visit(v);
  }
};

void validate(const VideoTrackingOptions& options);

struct VideoTrackingResult {
  PixelTracks tracks;  // frames × markers, marker 0 the most snout-ward (see snout_known)
  int width = 0, height = 0;
  int first_frame = 0;              // frame the tracks started in
  double detected_fraction = 0.0;   // present entries over frames × markers
  int identity_breaks = 0;          // re-acquisitions after a gap longer than max_gap_frames
  int gaps_closed = 0;              // shorter gaps bridged
  double unlinked_per_frame = 0.0;  // detections no track claimed, mean per fully searched frame
  bool snout_known = false;   // false: the motion was too small to tell the snout end, or seeded
  int markers_requested = 0;  // --markers (0: as many as found)
  FieldOfView field;          // where markers were searched for
  // Present when a requested marker is missing somewhere: which markers and frames (the text of
  // the warning that was logged).
  std::optional<std::string> missing_report;
  // converged: every requested marker in every frame; poor_fit: some missing (message: which,
  // where). Spelled as every engine's (core/termination.hpp).
  core::Termination termination = core::Termination::converged;
  std::string message;
};

// Reads every frame of `reader`. progress (optional) is called with the frame index.
VideoTrackingResult track_video(VideoReader& reader, const VideoTrackingOptions& options,
                                const std::function<void(int)>& progress = {});

}  // namespace scincus::tracking
