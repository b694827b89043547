#include "core/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace scincus::core {
namespace {
int& override_state() {
  static int state = -1;
  return state;
}
}  // namespace

void Progress::set_enabled_override(int state) { override_state() = state; }

Progress::Progress(std::string label, std::int64_t total)
    : label_(std::move(label)), total_(std::max<std::int64_t>(total, 1)) {
  enabled_ = override_state() >= 0 ? override_state() == 1 : ::isatty(STDERR_FILENO) == 1;
  start_ = last_draw_ = std::chrono::steady_clock::now();
}

Progress::~Progress() { finish(); }

void Progress::advance(std::int64_t steps) { set(done_ + steps); }

void Progress::set(std::int64_t done) {
  done_ = std::min(done, total_);
  draw(false);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (!enabled_) return;
  draw(true);
  std::fputc('\n', stderr);
}

void Progress::draw(bool force) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_draw_ < std::chrono::milliseconds(100) && done_ < total_) return;
  last_draw_ = now;
  const double fraction = double(done_) / double(total_);
  constexpr int kWidth = 30;
  const int filled = int(fraction * kWidth);
  std::string bar(filled, '#');
  bar.resize(kWidth, '-');
  const double elapsed_s = std::chrono::duration<double>(now - start_).count();
  std::fprintf(stderr, "\r%s [%s] %3d%% %.1fs", label_.c_str(), bar.c_str(),
               int(fraction * 100.0), elapsed_s);
  std::fflush(stderr);
}

}  // namespace scincus::core
