#pragma once
// A progress bar for long runs. It draws on stderr only when stderr is a terminal and stays quiet
// otherwise (CI logs, pipes, tests), so callers never need to check.
#include <chrono>
#include <cstdint>
#include <string>

namespace scincus::core {

class Progress {
 public:
  Progress(std::string label, std::int64_t total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(std::int64_t steps = 1);
  void set(std::int64_t done);
  void finish();
  bool drawing() const { return enabled_; }

  // Forces the bar off (for --json) or on (for tests of the drawing itself).
  static void set_enabled_override(int state);  // −1 auto, 0 off, 1 on

 private:
  void draw(bool force);

  std::string label_;
  std::int64_t total_;
  std::int64_t done_ = 0;
  bool enabled_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace scincus::core
