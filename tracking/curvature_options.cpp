#include "tracking/curvature_options.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace scincus::tracking {

void validate(const CurvatureOptions& options, int markers) {
  if (options.min_markers < 3) {
    throw core::InputError("", "min_markers", std::to_string(options.min_markers), "must be >= 3");
  }
  const auto& r = options.representation;
  if (r != "auto" && r != "graph" && r != "angle" && r != "natural") {
    throw core::InputError("", "representation", r, "auto, graph, angle or natural");
  }
  if (!(options.smoothing >= 0.0 && std::isfinite(options.smoothing))) {
    throw core::InputError("", "smoothing", core::format_value(options.smoothing),
                           "must be finite and >= 0");
  }
  if (options.smoothing > 0.0 && r != "natural") {
    throw core::InputError("", "smoothing", core::format_value(options.smoothing),
                           "applies to representation = natural only (the midline estimators "
                           "interpolate)");
  }
  const auto& given = options.marker_positions_s_m;
  if (markers >= 0 && !given.empty() && int(given.size()) != markers) {
    throw core::InputError("", "marker_positions_s_m", std::to_string(given.size()) + " values",
                           "one per marker (" + std::to_string(markers) + ")");
  }
  for (std::size_t i = 1; i < given.size(); ++i) {
    if (!(given[i] > given[i - 1])) {
      throw core::InputError("", "marker_positions_s_m", core::format_value(given[i]),
                             "must increase from snout to tail");
    }
  }
}

}  // namespace scincus::tracking
