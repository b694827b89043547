#pragma once
// Trial metadata (/meta) and the x-ray recording's description (/xray). Fields are listed once, in
// visit_fields (core/record_fields.hpp).
#include <limits>
#include <string>

#include "core/record_fields.hpp"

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

  template <class Visitor>
  static void visit_fields(Visitor&& v) {
    v(FieldInfo{.key = "animal", .doc = "animal identifier"}, &TrialMeta::animal);
    v(FieldInfo{.key = "trial", .doc = "trial identifier"}, &TrialMeta::trial);
    v(FieldInfo{.key = "date", .doc = "recording date"}, &TrialMeta::date);
    v(FieldInfo{.key = "svl_m", .unit = "m", .doc = "snout-vent length"}, &TrialMeta::svl_m);
    v(FieldInfo{.key = "body_length_m", .unit = "m", .doc = "snout to tail tip"},
      &TrialMeta::body_length_m);
    v(FieldInfo{.key = "medium", .doc = "granular medium"}, &TrialMeta::medium);
    v(FieldInfo{.key = "depth_m", .unit = "m", .doc = "burial depth"}, &TrialMeta::depth_m);
    v(FieldInfo{.key = "notes", .doc = "free text"}, &TrialMeta::notes);
  }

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

  template <class Visitor>
  static void visit_fields(Visitor&& v) {
    v(FieldInfo{.key = "source_path", .doc = "the video, as given"}, &XrayInfo::source_path);
    v(FieldInfo{.key = "fps", .unit = "Hz", .doc = "frame rate", .required = true}, &XrayInfo::fps);
    v(FieldInfo{.key = "px_per_m", .unit = "1/m", .doc = "image scale", .required = true},
      &XrayInfo::px_per_m);
    v(FieldInfo{.key = "frame_count", .doc = "frames in the video"}, &XrayInfo::frame_count);
    v(FieldInfo{.key = "width", .unit = "px", .doc = "frame width"}, &XrayInfo::width);
    v(FieldInfo{.key = "height", .unit = "px", .doc = "frame height"}, &XrayInfo::height);
    v(FieldInfo{.key = "time_offset_s", .unit = "s", .doc = "time of frame 0 on the trial clock"},
      &XrayInfo::time_offset_s);
  }
};

}  // namespace scincus::core
