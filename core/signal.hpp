#pragma once
// Uniformly sampled signals: one channel, and a multi-channel EMG recording with its channel map.
#include <optional>
#include <string>
#include <vector>

#include "core/matrix.hpp"
#include "core/side.hpp"

namespace scincus::core {

struct SampledSignal {
  std::vector<double> values;
  double fs_hz = 0.0;          // sampling rate
  double time_offset_s = 0.0;  // time of sample 0 on the trial clock (video frame 0 at t = 0)

  double time_s(std::size_t index) const { return time_offset_s + double(index) / fs_hz; }
  double duration_s() const { return fs_hz > 0 ? double(values.size()) / fs_hz : 0.0; }
};

// Where an electrode sits: its side and its body position as a fraction of snout–vent length.
struct EmgChannel {
  std::string name;
  std::optional<Side> side;
  std::optional<double> s_svl;
};

struct EmgRecording {
  std::vector<EmgChannel> channels;
  RowMatrix samples;  // channels × samples, volts (or the recorder's counts; see units)
  std::string units = "V";
  double fs_hz = 0.0;
  double time_offset_s = 0.0;

  int channel_count() const { return int(samples.rows()); }
  int sample_count() const { return int(samples.cols()); }
  SampledSignal channel(int index) const;
};

inline SampledSignal EmgRecording::channel(int index) const {
  SampledSignal signal;
  signal.values.assign(samples.row(index).data(), samples.row(index).data() + samples.cols());
  signal.fs_hz = fs_hz;
  signal.time_offset_s = time_offset_s;
  return signal;
}

}  // namespace scincus::core
