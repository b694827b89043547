#pragma once
// Muscle bursts found in an EMG channel.
#include <limits>
#include <optional>
#include <vector>

namespace scincus::core {

struct Burst {
  int channel = 0;
  std::optional<int> cycle;  // the locomotor cycle it belongs to, once cycles are cut
  double onset_s = 0.0;      // trial clock
  double offset_s = 0.0;
  double duration_s = 0.0;
  double area = 0.0;         // integral of the rectified filtered signal, units·s
  double intensity = 0.0;    // area / duration
  double normalized_intensity = std::numeric_limits<double>::quiet_NaN();  // / rest intensity
  double peak = 0.0;
  double median_frequency_hz = std::numeric_limits<double>::quiet_NaN();
  bool open = false;         // the burst touches the end of the record: offset_s is the record end
  bool open_onset = false;   // the burst touches the start: onset_s is the record start
};

using BurstTable = std::vector<Burst>;

}  // namespace scincus::core
