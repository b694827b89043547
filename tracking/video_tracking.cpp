#include "tracking/video_tracking.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/log.hpp"
#include "tracking/body_ordering.hpp"

namespace scincus::tracking {
namespace {
constexpr double kStrongFraction = 0.6;  // see strong_count
}  // namespace

void validate(const VideoTrackingOptions& o) {
  if (o.markers < 0 || o.markers > 1000) {
    throw core::InputError("", "--markers", std::to_string(o.markers), "between 1 and 1000");
  }
  if (o.search_frames < 1) {
    throw core::InputError("", "search_frames", std::to_string(o.search_frames), "at least 1");
  }
  if (!o.seeds_px.empty() && o.markers != 0 && o.markers != int(o.seeds_px.size())) {
    throw core::InputError("", "--markers", std::to_string(o.markers),
                           fmt::format("the number of seeds ({}) or nothing", o.seeds_px.size()));
  }
  for (const auto& seed : o.seeds_px) {
    if (!seed.allFinite()) {
      throw core::InputError("", "seed", fmt::format("({}, {})", seed.x(), seed.y()),
                             "finite first-frame positions");
    }
  }
  if (!(o.seed_min_snr > 0)) {
    throw core::InputError("", "seed_min_snr", core::format_value(o.seed_min_snr), "positive");
  }
  if (!o.field_mask.empty() && !o.field_polygon.empty()) {
    throw core::InputError("", "--field-polygon", o.field_polygon,
                           "either --field-mask or --field-polygon, not both");
  }
  validate(o.field);
  validate(o.detection);
  validate(o.linking);
}

namespace {

// Markers in one frame's detections (strongest first) when their number is not given: those
// within a factor of the strongest ones (the median of the top three), because the markers share
// one size and material, while what else passes the threshold (the body's tapering snout and
// tail tip, grain) is weaker. On the synthetic trials (CNR ≥ 5) the markers stand ≥ 10 noise SDs
// and the rest ≤ 8 with the strongest at ≈ 13; at lower contrast the count needs --markers.
int strong_count(const std::vector<Detection>& detections, double threshold_snr) {
  if (detections.empty()) return 0;
  std::vector<double> top;
  for (std::size_t i = 0; i < std::min<std::size_t>(3, detections.size()); ++i) {
    top.push_back(detections[i].snr);
  }
  std::sort(top.begin(), top.end());
  const double floor = std::max(threshold_snr, kStrongFraction * top[top.size() / 2]);
  int count = 0;
  for (const auto& d : detections) count += d.snr >= floor;
  return count;
}

FieldOfView make_field(const cv::Mat& frame, const VideoTrackingOptions& options) {
  const double margin = options.field.margin_px;
  if (!options.field_mask.empty()) {
    return field_from_mask(options.field_mask, frame.cols, frame.rows, margin);
  }
  if (!options.field_polygon.empty()) {
    return field_from_polygon(options.field_polygon, frame.cols, frame.rows, margin);
  }
  return find_field_of_view(frame, options.detection.marker_diameter_px, options.field);
}

// "0–4, 9, 12–13": frames as ranges, at most max_ranges of them.
std::string frame_ranges(const std::vector<int>& frames, std::size_t max_ranges = 6) {
  std::string text;
  std::size_t ranges = 0;
  for (std::size_t i = 0; i < frames.size();) {
    std::size_t j = i;
    while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
    if (ranges == max_ranges) {
      text += fmt::format(", … ({} frames in all)", frames.size());
      break;
    }
    if (!text.empty()) text += ", ";
    text += j > i ? fmt::format("{}–{}", frames[i], frames[j]) : std::to_string(frames[i]);
    ++ranges;
    i = j + 1;
  }
  return text;
}

// The warning for markers missing anywhere (nullopt when every requested marker is everywhere).
std::optional<std::string> missing_report(const PixelTracks& tracks, int requested,
                                          const std::string& source) {
  std::string text;
  const int markers = tracks.markers();
  if (requested > markers) {
    text += fmt::format(
        "{} of the {} requested markers were never found (at most {} marker-like "
        "spots in the frames searched); they are not tracked",
        requested - markers, requested, markers);
  }
  int listed = 0;
  for (int j = 0; j < markers; ++j) {
    std::vector<int> missing;
    for (int k = 0; k < tracks.frames(); ++k) {
      if (!std::isfinite(tracks.x_px(k, j))) missing.push_back(k);
    }
    if (missing.empty()) continue;
    if (listed++ == 10) {
      text += "; …";
      break;
    }
    if (!text.empty()) text += "; ";
    text += fmt::format("marker {} missing in frames {}", j, frame_ranges(missing));
  }
  if (text.empty()) return std::nullopt;
  return fmt::format("{}: {}", source, text);
}

// A full preparation (and, unseeded, detection) at least this often: it refreshes the band-pass
// noise level the windowed frames use; unseeded tracking also detects in full wherever a window
// search fails.
constexpr int kFullSearchEvery = 50;

// Seeded tracking (see the header): every track searches near its prediction.
VideoTrackingResult track_seeded(VideoReader& reader, const VideoTrackingOptions& options,
                                 const std::function<void(int)>& progress) {
  MarkerDetector detector(options.detection);
  VideoTrackingResult result;
  result.width = reader.width();
  result.height = reader.height();
  const int markers = int(options.seeds_px.size());
  const double gate =
      options.linking.gate_px > 0 ? options.linking.gate_px : options.detection.marker_diameter_px;
  std::vector<std::vector<std::optional<Detection>>> rows;
  std::unique_ptr<Linker> linker;
  long present = 0;
  std::optional<PreparedFrame> reference;  // the last frame prepared in full
  int reference_frame = -1;
  cv::Mat frame;
  int index = 0;
  for (; reader.read(frame); ++index) {
    if (progress) progress(index);
    for (const auto& seed : options.seeds_px) {
      if (seed.x() < -0.5 || seed.y() < -0.5 || seed.x() > frame.cols - 0.5 ||
          seed.y() > frame.rows - 0.5) {
        throw core::InputError(reader.source().string(), "seed",
                               fmt::format("({}, {})", seed.x(), seed.y()),
                               fmt::format("inside the {}x{} frame", frame.cols, frame.rows));
      }
    }
    if (index == 0) result.field = make_field(frame, options);
    // Only the searches near each track read the frame: the full-frame candidate search runs on
    // the first frame and every kFullSearchEvery-th (the band-pass noise level the rest use).
    if (!reference || index - reference_frame >= kFullSearchEvery) {
      reference.emplace(detector.prepare(frame));
      reference_frame = index;
    }
    const PreparedFrame windowed = index == reference_frame
                                       ? PreparedFrame{}
                                       : detector.prepare_windows(frame, {}, *reference);
    const PreparedFrame& prepared = index == reference_frame ? *reference : windowed;
    std::vector<Detection> candidates;
    std::vector<std::optional<Detection>> row(static_cast<std::size_t>(markers));
    if (!linker) {
      auto search_seeds = [&] {
        for (int i = 0; i < markers; ++i) {
          const auto& seed = options.seeds_px[std::size_t(i)];
          const auto near =
              detector.search_near(prepared, seed.x(), seed.y(), gate, options.seed_min_snr, 1);
          row[std::size_t(i)] = near.empty() ? std::nullopt : std::optional(near.front());
        }
      };
      search_seeds();
      if (detector.needs_profile()) {
        // marker_profile auto: the spot's edge blur from the seeded beads, then again with it.
        std::vector<Detection> seeded;
        for (const auto& d : row)
          if (d) seeded.push_back(*d);
        if (detector.adapt_profile(prepared, seeded)) search_seeds();
      }
      std::vector<Eigen::Vector2d> start;
      for (int i = 0; i < markers; ++i) {
        const auto& seed = options.seeds_px[std::size_t(i)];
        start.push_back(row[std::size_t(i)]
                            ? Eigen::Vector2d(row[std::size_t(i)]->x_px, row[std::size_t(i)]->y_px)
                            : seed);
      }
      linker = std::make_unique<Linker>(start, index, gate, options.linking);
    } else {
      for (int i = 0; i < markers; ++i) {
        const Eigen::Vector2d p = linker->predict(i, index);
        const double radius =
            gate + options.linking.gate_growth_px * std::max(0, index - linker->last_frame(i) - 1);
        // Only each track's strongest peak: offering weaker ones lets a track whose marker has
        // merged with a neighbour's (two beads closer than ~1.5 diameters) drift onto unrelated
        // structure; with one peak each, the pair shares it and one is missing until they part.
        for (const auto& d :
             detector.search_near(prepared, p.x(), p.y(), radius, options.seed_min_snr, 1)) {
          bool duplicate = false;
          for (const auto& c : candidates) {
            duplicate = duplicate || std::hypot(c.x_px - d.x_px, c.y_px - d.y_px) < 0.5;
          }
          if (!duplicate) candidates.push_back(d);
        }
      }
      if (detector.needs_profile()) detector.adapt_profile(prepared, candidates);
      const auto assigned = linker->link(index, candidates);
      for (int i = 0; i < markers; ++i) {
        const int j = assigned[std::size_t(i)];
        if (j >= 0) row[std::size_t(i)] = candidates[std::size_t(j)];
      }
    }
    rows.push_back(std::move(row));
  }
  result.tracks.resize(index, markers);
  result.tracks.method = std::string(to_string(options.detection.method));
  for (std::size_t k = 0; k < rows.size(); ++k) {
    for (int i = 0; i < markers; ++i) {
      const auto& d = rows[k][std::size_t(i)];
      if (!d) continue;
      result.tracks.x_px(int(k), i) = d->x_px;
      result.tracks.y_px(int(k), i) = d->y_px;
      result.tracks.quality(int(k), i) = d->quality;
      ++present;
    }
  }
  result.detected_fraction = double(present) / std::max(1.0, double(index) * markers);
  result.identity_breaks = linker ? linker->identity_breaks() : 0;
  result.gaps_closed = linker ? linker->gaps_closed() : 0;
  result.snout_known = false;  // the seeds' order is kept
  result.markers_requested = markers;
  result.missing_report = missing_report(result.tracks, markers, reader.source().string());
  return result;
}

}  // namespace

namespace {

// One marker-like spot per track near its prediction, within its gate, each a different one, as
// detect() would accept it (likeness, significance, field of view). False when some track has
// none: the frame then needs the full detection (a lost marker, a merge, a marker leaving).
bool search_windows(const MarkerDetector& detector, const Linker& linker,
                    const PreparedFrame& frame, int index, const VideoTrackingOptions& options,
                    std::vector<Detection>& candidates) {
  const DetectionOptions& o = detector.options();
  const double gate = options.linking.gate_px > 0 ? options.linking.gate_px : o.marker_diameter_px;
  for (int i = 0; i < linker.tracks(); ++i) {
    const Eigen::Vector2d p = linker.predict(i, index);
    const double radius =
        gate + options.linking.gate_growth_px * std::max(0, index - linker.last_frame(i) - 1);
    const auto near = detector.search_near(frame, p.x(), p.y(), radius, options.seed_min_snr, 1);
    if (near.empty()) return false;
    const Detection& d = near.front();
    if (d.likeness < o.min_likeness || d.significance < o.min_significance) return false;
    if (std::hypot(d.x_px - p.x(), d.y_px - p.y()) > radius) return false;
    if (!frame.usable(d.x_px, d.y_px)) return false;
    for (const auto& c : candidates) {
      if (std::hypot(c.x_px - d.x_px, c.y_px - d.y_px) < 0.5 * o.marker_diameter_px) return false;
    }
    candidates.push_back(d);
  }
  return true;
}

// Unseeded tracking: the markers are found (see the header).
VideoTrackingResult track_found(VideoReader& reader, const VideoTrackingOptions& options,
                                const std::function<void(int)>& progress) {
  MarkerDetector detector(options.detection);
  VideoTrackingResult result;
  result.width = reader.width();
  result.height = reader.height();
  const double diameter = options.detection.marker_diameter_px;
  const std::string source = reader.source().string();

  const int requested = options.markers;
  int markers = options.markers;
  int start = -1;
  std::unique_ptr<Linker> linker;
  std::vector<std::vector<Detection>> pending;  // detections of the frames searched so far
  std::vector<std::vector<Detection>> rows;     // per frame from `start`, one entry per track
  std::vector<std::vector<char>> found;         // per frame from `start`, per track
  long unlinked = 0;
  int fully_linked = 0;  // frames after the start linked from a full-frame detection
  // The last frame prepared in full: its band-pass noise level serves the windowed frames.
  std::optional<PreparedFrame> reference;
  int reference_frame = -1;

  auto not_found = [&](std::size_t searched) {
    std::size_t most = 0;
    for (const auto& p : pending) most = std::max(most, p.size());
    return core::InputError(source, "--markers", std::to_string(markers),
                            fmt::format("at most {} markers of about {} px are visible in the "
                                        "first {} frames",
                                        most, core::format_value(diameter), searched));
  };
  auto begin_tracks = [&](int frame) {
    std::vector<Detection> initial = pending[std::size_t(frame)];  // strongest first
    initial.resize(std::size_t(markers));
    std::vector<Eigen::Vector2d> points;
    for (const auto& d : initial) points.emplace_back(d.x_px, d.y_px);
    std::vector<Eigen::Vector2d> ordered;
    std::vector<Detection> row;
    for (int i : chain_order(points)) {
      ordered.push_back(points[std::size_t(i)]);
      row.push_back(initial[std::size_t(i)]);
    }
    const double gate = options.linking.gate_px > 0 ? options.linking.gate_px : diameter;
    linker = std::make_unique<Linker>(ordered, frame, gate, options.linking);
    start = frame;
    rows.push_back(row);
    found.emplace_back(std::size_t(markers), char(1));
  };
  // full: detections from the whole frame (counted in unlinked), not only near each track.
  auto link = [&](int frame, const std::vector<Detection>& detections, bool full = true) {
    const auto a = linker->link(frame, detections);
    std::vector<Detection> row(static_cast<std::size_t>(markers));
    std::vector<char> present(std::size_t(markers), 0);
    int claimed = 0;
    for (int i = 0; i < markers; ++i) {
      const int j = a[std::size_t(i)];
      if (j < 0) continue;
      row[std::size_t(i)] = detections[std::size_t(j)];
      present[std::size_t(i)] = 1;
      ++claimed;
    }
    if (full) unlinked += long(detections.size()) - claimed, ++fully_linked;
    rows.push_back(std::move(row));
    found.push_back(std::move(present));
  };

  // Too few marker-like spots in every searched frame: track those there are, from the first frame
  // that shows the most (honest failure, see the header).
  auto begin_short = [&](int searched) {
    std::size_t most = 0;
    int best = 0;
    for (int k = 0; k < searched; ++k) {
      if (pending[std::size_t(k)].size() > most) most = pending[std::size_t(k)].size(), best = k;
    }
    if (most == 0) throw not_found(std::size_t(searched));
    markers = int(most);
    begin_tracks(best);
    for (int k = best + 1; k < searched; ++k) {
      pending[std::size_t(k)].resize(
          std::min(pending[std::size_t(k)].size(), std::size_t(4 * markers + 16)));
      link(k, pending[std::size_t(k)]);
    }
  };

  cv::Mat frame;
  int index = 0;
  for (; reader.read(frame); ++index) {
    if (progress) progress(index);
    if (index == 0) result.field = make_field(frame, options);
    if (start >= 0 && index - reference_frame < kFullSearchEvery) {
      const PreparedFrame windows =
          detector.prepare_windows(frame, result.field.usable, *reference);
      std::vector<Detection> candidates;
      if (search_windows(detector, *linker, windows, index, options, candidates)) {
        link(index, candidates, false);
        continue;
      }
    }
    const PreparedFrame& prepared = reference.emplace(detector.prepare(frame, result.field.usable));
    reference_frame = index;
    // marker_profile auto: the spot's edge blur from this frame's detections, then again with it.
    auto detect = [&](int max_count) {
      std::vector<Detection> detections = detector.detect(prepared, max_count);
      if (detector.needs_profile() && detector.adapt_profile(prepared, detections)) {
        detections = detector.detect(prepared, max_count);
      }
      return detections;
    };
    if (start >= 0) {
      link(index, detect(4 * markers + 16));
      continue;
    }
    pending.push_back(detect(markers > 0 ? 4 * markers + 16 : 0));
    const int searched = int(pending.size());
    if (markers > 0) {
      if (int(pending.back().size()) >= markers) {
        begin_tracks(searched - 1);
      } else if (searched == options.search_frames) {
        begin_short(searched);
      }
      continue;
    }
    if (searched < options.search_frames) continue;
    // markers = 0: the median count over the searched frames.
    std::vector<int> counts;
    for (const auto& p : pending)
      counts.push_back(strong_count(p, options.detection.threshold_snr));
    std::nth_element(counts.begin(), counts.begin() + std::ptrdiff_t(counts.size() / 2),
                     counts.end());
    markers = counts[counts.size() / 2];
    if (markers == 0) {
      throw core::InputError(source, "markers", "none found",
                             fmt::format("dark markers of about {} px in the first {} frames",
                                         core::format_value(diameter), searched));
    }
    int first = 0;
    while (int(pending[std::size_t(first)].size()) < markers) ++first;
    begin_tracks(first);
    for (int k = first + 1; k < searched; ++k) {
      pending[std::size_t(k)].resize(
          std::min(pending[std::size_t(k)].size(), std::size_t(4 * markers + 16)));
      link(k, pending[std::size_t(k)]);
    }
  }
  const int frames = index;
  if (start < 0 && markers == 0 && !pending.empty()) {
    // Fewer frames than search_frames: decide on the frames there are.
    std::vector<int> counts;
    for (const auto& p : pending)
      counts.push_back(strong_count(p, options.detection.threshold_snr));
    std::sort(counts.begin(), counts.end());
    markers = counts[counts.size() / 2];
    if (markers > 0) {
      int first = 0;
      while (int(pending[std::size_t(first)].size()) < markers) ++first;
      begin_tracks(first);
      for (int k = first + 1; k < frames; ++k) link(k, pending[std::size_t(k)]);
    }
  }
  if (start < 0 && markers > 0 && !pending.empty()) begin_short(int(pending.size()));
  if (start < 0) {
    if (markers > 0) throw not_found(pending.size());
    throw core::InputError(
        source, "markers", "none found",
        fmt::format("dark markers of about {} px", core::format_value(diameter)));
  }
  result.first_frame = start;
  result.tracks.resize(frames, markers);
  result.tracks.method = std::string(to_string(options.detection.method));
  long present = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const int k = start + int(r);
    for (int i = 0; i < markers; ++i) {
      if (!found[r][std::size_t(i)]) continue;
      const Detection& d = rows[r][std::size_t(i)];
      result.tracks.x_px(k, i) = d.x_px;
      result.tracks.y_px(k, i) = d.y_px;
      result.tracks.quality(k, i) = d.quality;
      ++present;
    }
  }
  result.markers_requested = std::max(requested, markers);
  result.detected_fraction = double(present) / (double(frames) * result.markers_requested);
  result.identity_breaks = linker->identity_breaks();
  result.gaps_closed = linker->gaps_closed();
  // Over the frames detected in full and the start (windowed frames offer each track only its own
  // candidate, so none is left over there).
  result.unlinked_per_frame = double(unlinked) / (fully_linked + 1);
  result.snout_known = order_snout_to_tail(result.tracks);
  result.missing_report = missing_report(result.tracks, result.markers_requested, source);
  if (!result.snout_known) {
    core::log().warn(
        "{}: the markers barely move, so the snout end cannot be told from the motion; marker 0 "
        "is the chain end found first",
        source);
  }
  return result;
}

}  // namespace

VideoTrackingResult track_video(VideoReader& reader, const VideoTrackingOptions& options,
                                const std::function<void(int)>& progress) {
  validate(options);
  VideoTrackingResult result = options.seeds_px.empty() ? track_found(reader, options, progress)
                                                        : track_seeded(reader, options, progress);
  result.termination =
      result.missing_report ? core::Termination::poor_fit : core::Termination::converged;
  result.message = result.missing_report
                       ? *result.missing_report
                       : fmt::format("{} markers found in every one of {} frames",
                                     result.tracks.markers(), result.tracks.frames());
  if (result.missing_report) {
    if (options.strict) {
      throw core::InputError(reader.source().string(), "--strict", *result.missing_report,
                             "every requested marker found in every frame");
    }
    core::log().warn("{}", *result.missing_report);
  }
  return result;
}

}  // namespace scincus::tracking
