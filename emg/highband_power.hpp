#pragma once
// The power of a stretch of the filtered signal above a frequency, the quantity the ECG rule
// (BurstOptions::spike_reject_hz) and the low-frequency burst test compare with the rest's.
#include <cstddef>
#include <span>
#include <vector>

#include "emg/filters.hpp"

namespace scincus::emg {

// Mean square of x[start, end) after a causal high-pass, run from `lead` samples earlier so its
// start-up transient has died out (power needs no zero phase). The filtered stretch, from
// `start`, is left in `out` when given (for statistics beyond the mean square).
double highband_power(std::span<const double> x, std::size_t start, std::size_t end,
                      const Sos& highpass, std::size_t lead, std::vector<double>* out = nullptr);

}  // namespace scincus::emg
