// The progress bar draws only on a terminal (or when forced) and is silent otherwise.
#include "core/progress.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>

#include "tests/support/test_support.hpp"

namespace scincus::core {
namespace {

// Runs body with stderr redirected to a file and returns what it wrote.
template <class Body>
std::string capture_stderr(Body body) {
  testing::TempDir dir;
  const auto path = dir / "stderr";
  std::fflush(stderr);
  const int saved = ::dup(STDERR_FILENO);
  std::FILE* sink = std::fopen(path.c_str(), "w");
  ::dup2(::fileno(sink), STDERR_FILENO);
  body();
  std::fflush(stderr);
  ::dup2(saved, STDERR_FILENO);
  ::close(saved);
  std::fclose(sink);
  return testing::read_file(path);
}

TEST(Progress, SilentWhenNotATerminal) {
  Progress::set_enabled_override(-1);
  const std::string written = capture_stderr([] {
    Progress bar("quiet", 10);
    EXPECT_FALSE(bar.drawing());  // stderr is a file here
    for (int i = 0; i < 10; ++i) bar.advance();
  });
  EXPECT_TRUE(written.empty()) << written;
}

TEST(Progress, DrawsLabelAndPercentWhenEnabled) {
  Progress::set_enabled_override(1);
  const std::string written = capture_stderr([] {
    Progress bar("settling", 4);
    bar.set(10);  // clamped to the total
    bar.finish();
  });
  Progress::set_enabled_override(-1);
  EXPECT_NE(written.find("settling"), std::string::npos);
  EXPECT_NE(written.find("100%"), std::string::npos);
  EXPECT_EQ(written.back(), '\n');
}

}  // namespace
}  // namespace scincus::core
