#include "tracking/pixel_tracks.hpp"

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "core/atomic_output.hpp"
#include "core/error.hpp"
#include "tracking/csv_text.hpp"

namespace scincus::tracking {

void PixelTracks::resize(int frame_count, int marker_count) {
  const double nan = std::nan("");
  x_px = core::RowMatrix::Constant(frame_count, marker_count, nan);
  y_px = core::RowMatrix::Constant(frame_count, marker_count, nan);
  quality = core::RowMatrixF::Zero(frame_count, marker_count);
}

core::MarkerTracks to_lab_frame(const PixelTracks& tracks, double fps, double px_per_m) {
  if (!(std::isfinite(fps) && fps > 0.0)) {
    throw core::InputError("", "--fps", core::format_value(fps), "must be finite and > 0");
  }
  if (!(std::isfinite(px_per_m) && px_per_m > 0.0)) {
    throw core::InputError("", "--px-per-mm", core::format_value(px_per_m * 1e-3),
                           "must be finite and > 0");
  }
  core::MarkerTracks lab;
  lab.resize(tracks.frames(), tracks.markers());
  lab.fps = fps;
  lab.method = tracks.method;
  for (int f = 0; f < tracks.frames(); ++f) {
    for (int m = 0; m < tracks.markers(); ++m) {
      const double x = tracks.x_px(f, m), y = tracks.y_px(f, m);
      if (!std::isfinite(x) || !std::isfinite(y)) continue;  // missing stays NaN in both
      lab.x_m(f, m) = x / px_per_m;
      lab.y_m(f, m) = -y / px_per_m;  // image y runs down, the lab's y up (the animal's left)
      lab.quality(f, m) = tracks.quality(f, m);
    }
  }
  return lab;
}

PixelTracks to_pixels(const core::MarkerTracks& tracks, double px_per_m) {
  PixelTracks pixels;
  pixels.resize(tracks.frames(), tracks.markers());
  pixels.method = tracks.method;
  for (int f = 0; f < tracks.frames(); ++f) {
    for (int m = 0; m < tracks.markers(); ++m) {
      if (!tracks.present(f, m)) continue;
      pixels.x_px(f, m) = tracks.x_m(f, m) * px_per_m;
      pixels.y_px(f, m) = -tracks.y_m(f, m) * px_per_m;
      pixels.quality(f, m) = tracks.quality(f, m);
    }
  }
  return pixels;
}

void write_tracks_csv(const std::filesystem::path& path, const PixelTracks& tracks) {
  std::string text = "frame,marker,x_px,y_px,quality\n";
  text.reserve(text.size() + std::size_t(tracks.frames()) * std::size_t(tracks.markers()) * 32);
  for (int f = 0; f < tracks.frames(); ++f) {
    for (int m = 0; m < tracks.markers(); ++m) {
      const double x = tracks.x_px(f, m), y = tracks.y_px(f, m);
      if (std::isfinite(x) && std::isfinite(y)) {
        text += fmt::format("{},{},{:.4f},{:.4f},{:.4f}\n", f, m, x, y, tracks.quality(f, m));
      } else {
        text += fmt::format("{},{},,,0\n", f, m);
      }
    }
  }
  core::write_text_file(path, text);
}

PixelTracks read_tracks_csv(const std::filesystem::path& path) {
  const std::string text = core::read_text_file(path);
  const std::string file = path.string();
  TextLines lines(text);
  std::string_view header;
  int header_line = 0;
  if (!lines.next(header, header_line)) {
    throw core::InputError(file, "line 1", "empty file",
                           "expected the header frame,marker,x_px,y_px,quality");
  }
  const auto names = split_fields(header);
  const std::vector<std::string> expected = {"frame", "marker", "x_px", "y_px", "quality"};
  bool header_ok = names.size() >= 4;
  for (std::size_t i = 0; header_ok && i < names.size() && i < expected.size(); ++i) {
    header_ok = trim(names[i]) == expected[i];
  }
  if (!header_ok || names.size() > 5) {
    throw core::InputError(file, fmt::format("line {}", header_line), std::string(header),
                           "expected the header frame,marker,x_px,y_px,quality");
  }
  const bool has_quality = names.size() == 5;

  struct Row {
    int frame, marker;
    double x, y;
    float quality;
  };
  std::vector<Row> rows;
  int max_frame = -1, max_marker = -1;
  std::string_view line;
  int number = 0;
  while (lines.next(line, number)) {
    const auto fields = split_fields(line);
    const auto where = fmt::format("line {}", number);
    if (fields.size() != names.size()) {
      throw core::InputError(file, where, std::string(line),
                             fmt::format("expected {} comma-separated fields", names.size()));
    }
    Row row{};
    if (!parse_int(fields[0], row.frame) || row.frame < 0) {
      throw core::InputError(file, where + " (frame)", std::string(fields[0]),
                             "expected an integer >= 0");
    }
    if (!parse_int(fields[1], row.marker) || row.marker < 0) {
      throw core::InputError(file, where + " (marker)", std::string(fields[1]),
                             "expected an integer >= 0");
    }
    const bool x_empty = trim(fields[2]).empty(), y_empty = trim(fields[3]).empty();
    if (x_empty != y_empty) {
      throw core::InputError(file, where, std::string(line),
                             "x_px and y_px must both be given or both be empty");
    }
    row.x = row.y = std::nan("");
    if (!x_empty) {
      if (!parse_number(fields[2], row.x)) {
        throw core::InputError(file, where + " (x_px)", std::string(fields[2]),
                               "expected a number");
      }
      if (!parse_number(fields[3], row.y)) {
        throw core::InputError(file, where + " (y_px)", std::string(fields[3]),
                               "expected a number");
      }
      if (std::isfinite(row.x) != std::isfinite(row.y)) {
        throw core::InputError(file, where, std::string(line),
                               "x_px and y_px must both be finite or both missing");
      }
    }
    row.quality = std::isfinite(row.x) ? 1.0f : 0.0f;
    if (has_quality) {
      double q = 0.0;
      if (trim(fields[4]).empty()) {
        q = std::isfinite(row.x) ? 1.0 : 0.0;
      } else if (!parse_number(fields[4], q) || !(q >= 0.0 && q <= 1.0)) {
        throw core::InputError(file, where + " (quality)", std::string(fields[4]),
                               "expected a number in [0, 1]");
      }
      row.quality = std::isfinite(row.x) ? float(q) : 0.0f;
    }
    max_frame = std::max(max_frame, row.frame);
    max_marker = std::max(max_marker, row.marker);
    rows.push_back(row);
  }
  if (rows.empty()) {
    throw core::InputError(file, "line 2", "no rows", "expected one row per frame and marker");
  }
  PixelTracks tracks;
  tracks.method = "csv";
  tracks.resize(max_frame + 1, max_marker + 1);
  std::vector<char> seen(std::size_t(max_frame + 1) * std::size_t(max_marker + 1), 0);
  for (const Row& row : rows) {
    char& flag =
        seen[std::size_t(row.frame) * std::size_t(max_marker + 1) + std::size_t(row.marker)];
    if (flag) {
      throw core::InputError(file, fmt::format("frame {} marker {}", row.frame, row.marker),
                             "repeated", "expected one row per frame and marker");
    }
    flag = 1;
    tracks.x_px(row.frame, row.marker) = row.x;
    tracks.y_px(row.frame, row.marker) = row.y;
    tracks.quality(row.frame, row.marker) = row.quality;
  }
  return tracks;
}

}  // namespace scincus::tracking
