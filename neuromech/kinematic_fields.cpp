#include "neuromech/kinematic_fields.hpp"

#include <cmath>
#include <limits>

namespace scincus::neuromech {

core::Field lateral_displacement_field(const core::MarkerTracks& tracks, double heading_rad,
                                       double first_marker_s_m) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Built in one aggregate initialization: GCC 12 warns falsely (-Wrestrict) on assigning a
  // literal to the name of a default-constructed Field here.
  core::Field field{
      "lateral_displacement", "m", "Y > 0: to the animal's left of its mean line", {}, {}, {}};
  const int frames = tracks.frames(), markers = tracks.markers();
  field.values = core::RowMatrix::Constant(frames, markers, nan);
  const double c = std::cos(heading_rad), s = std::sin(heading_rad);
  std::vector<double> spacing_sum(std::size_t(std::max(markers - 1, 0)), 0.0);
  std::vector<int> spacing_n(spacing_sum.size(), 0);
  for (int k = 0; k < frames; ++k) {
    field.times_s.push_back(tracks.time_s(k));
    double sum = 0.0;
    int n = 0;
    for (int j = 0; j < markers; ++j) {
      if (!tracks.present(k, j)) continue;
      const double y = -s * tracks.x_m(k, j) + c * tracks.y_m(k, j);
      field.values(k, j) = y;
      sum += y;
      ++n;
    }
    if (n > 0) {
      for (int j = 0; j < markers; ++j) field.values(k, j) -= sum / n;
    }
    for (int j = 0; j + 1 < markers; ++j) {
      if (!tracks.present(k, j) || !tracks.present(k, j + 1)) continue;
      spacing_sum[std::size_t(j)] += std::hypot(tracks.x_m(k, j + 1) - tracks.x_m(k, j),
                                                tracks.y_m(k, j + 1) - tracks.y_m(k, j));
      ++spacing_n[std::size_t(j)];
    }
  }
  double position = first_marker_s_m;
  for (int j = 0; j < markers; ++j) {
    field.positions_s_m.push_back(position);
    if (j + 1 < markers && spacing_n[std::size_t(j)] > 0) {
      position += spacing_sum[std::size_t(j)] / spacing_n[std::size_t(j)];
    }
  }
  return field;
}

}  // namespace scincus::neuromech
