#pragma once
// Muscle bursts found in an EMG channel. Fields are listed once, in visit_fields
// (core/record_fields.hpp): the /emg/bursts table and the Python columns come from it.
#include <limits>
#include <optional>
#include <vector>

#include "core/record_fields.hpp"

namespace scincus::core {

struct Burst {
  int channel = 0;
  std::optional<int> cycle;  // the locomotor cycle it belongs to, once cycles are cut
  double onset_s = 0.0;      // trial clock
  double offset_s = 0.0;
  double duration_s = 0.0;
  double area = 0.0;       // integral of the rectified filtered signal, units·s
  double intensity = 0.0;  // area / duration
  double normalized_intensity = std::numeric_limits<double>::quiet_NaN();  // / rest intensity
  double peak = 0.0;
  double median_frequency_hz = std::numeric_limits<double>::quiet_NaN();
  bool open = false;        // the burst touches the end of the record: offset_s is the record end
  bool open_onset = false;  // the burst touches the start: onset_s is the record start

  template <class Visitor>
  static void visit_fields(Visitor&& v) {
    v(FieldInfo{.key = "channel", .doc = "EMG channel index"}, &Burst::channel);
    v(FieldInfo{.key = "cycle", .doc = "locomotor cycle (-1 on disk where not assigned)"},
      &Burst::cycle);
    v(FieldInfo{.key = "onset_s", .unit = "s", .doc = "start, trial clock"}, &Burst::onset_s);
    v(FieldInfo{.key = "offset_s", .unit = "s", .doc = "end, trial clock"}, &Burst::offset_s);
    v(FieldInfo{.key = "duration_s", .unit = "s", .doc = "offset - onset"}, &Burst::duration_s);
    v(FieldInfo{.key = "area", .unit = "signal units * s", .doc = "integral of the envelope"},
      &Burst::area);
    v(FieldInfo{.key = "intensity", .unit = "signal units", .doc = "area / duration"},
      &Burst::intensity);
    v(FieldInfo{.key = "normalized_intensity", .unit = "1", .doc = "intensity / rest intensity"},
      &Burst::normalized_intensity);
    v(FieldInfo{.key = "peak", .unit = "signal units", .doc = "largest envelope value"},
      &Burst::peak);
    v(FieldInfo{.key = "median_frequency_hz", .unit = "Hz", .doc = "median of the power spectrum"},
      &Burst::median_frequency_hz);
    v(FieldInfo{.key = "open", .doc = "touches the end of the record"}, &Burst::open);
    v(FieldInfo{.key = "open_onset", .doc = "touches the start of the record"}, &Burst::open_onset);
  }
};

using BurstTable = std::vector<Burst>;

}  // namespace scincus::core
