#include "emg/highband_power.hpp"

#include <algorithm>

#include "core/thread_scratch.hpp"

namespace scincus::emg {

namespace {
struct HighbandScratch {  // one per thread (core/thread_scratch.hpp)
  std::vector<double> segment;
};
}  // namespace

double highband_power(std::span<const double> x, std::size_t start, std::size_t end,
                      const Sos& highpass, std::size_t lead, std::vector<double>* out) {
  const std::size_t from = start > lead ? start - lead : 0;
  std::vector<double>& segment = core::thread_scratch<HighbandScratch>().segment;
  segment.assign(x.begin() + std::ptrdiff_t(from), x.begin() + std::ptrdiff_t(end));
  sosfilt(highpass, segment);
  double ss = 0.0;
  for (std::size_t i = start - from; i < segment.size(); ++i) ss += segment[i] * segment[i];
  if (out) out->assign(segment.begin() + std::ptrdiff_t(start - from), segment.end());
  return ss / double(std::max<std::size_t>(1, end - start));
}

}  // namespace scincus::emg
