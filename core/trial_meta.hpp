#pragma once
// Trial metadata (/meta) and the x-ray recording's description (/xray).
#include <limits>
#include <string>

namespace scincus::core {

struct TrialMeta {
  std::string animal;
  std::string trial;
  std::string date;
  double svl_m = std::numeric_limits<double>::quiet_NaN();  // snout–vent length
  double body_length_m = std::numeric_limits<double>::quiet_NaN();
  std::string medium;
  double depth_m = std::numeric_limits<double>::quiet_NaN();
  std::string notes;

  // Body position conversions; SVL fractions are what labs report for electrodes.
  double svl_to_m(double s_svl) const { return s_svl * svl_m; }
  double m_to_svl(double s_m) const { return s_m / svl_m; }
};

struct XrayInfo {
  std::string source_path;
  double fps = 0.0;
  double px_per_m = 0.0;
  int frame_count = 0;
  int width = 0;
  int height = 0;
  double time_offset_s = 0.0;
};

}  // namespace scincus::core
