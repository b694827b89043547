#include "emg/sync.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace scincus::emg {

double rising_edge_time(std::span<const double> trigger, double fs_hz, double time_offset_s,
                        const std::string& channel_name) {
  if (trigger.size() < 2) {
    throw core::InputError("", "--trigger " + channel_name, "fewer than 2 samples",
                           "a trigger signal");
  }
  const auto [lo, hi] = std::minmax_element(trigger.begin(), trigger.end());
  const double level = 0.5 * (*lo + *hi);
  if (!(*hi > *lo)) {
    throw core::InputError("", "--trigger " + channel_name, "a constant signal",
                           "a channel with a rising edge");
  }
  // Start from a sample below the level, so a record that starts high is not an edge at 0.
  std::size_t i = 0;
  while (i < trigger.size() && trigger[i] >= level) ++i;
  for (; i + 1 < trigger.size(); ++i) {
    if (trigger[i] < level && trigger[i + 1] >= level) {
      const double fraction = (level - trigger[i]) / (trigger[i + 1] - trigger[i]);
      return time_offset_s + (double(i) + fraction) / fs_hz;
    }
  }
  throw core::InputError("", "--trigger " + channel_name, "no rising edge",
                         "a channel that goes from low to high");
}

void apply_time_offset(core::EmgRecording& recording, double offset_s) {
  recording.time_offset_s += offset_s;
}

void align_to_trigger(core::EmgRecording& recording, std::span<const double> trigger,
                      const std::string& channel_name) {
  const double edge =
      rising_edge_time(trigger, recording.fs_hz, recording.time_offset_s, channel_name);
  recording.time_offset_s -= edge;
}

}  // namespace scincus::emg
