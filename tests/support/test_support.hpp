#pragma once
// Helpers for tests: a temporary folder removed at the end, running the scincus executable with
// its exit code and both output streams, and the shared recordings folder (tests skip without it).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace scincus::testing {

class TempDir {
 public:
  TempDir() {
    std::random_device device;
    path_ = std::filesystem::temp_directory_path() /
            ("scincus-test-" + std::to_string(::getpid()) + "-" + std::to_string(device()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << stream.rdbuf();
  return buffer.str();
}

inline void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream stream(path, std::ios::binary);
  stream << text;
}

// Runs `scincus <arguments>` through the shell (arguments are passed as written).
inline CommandResult run_scincus(const std::string& arguments) {
  TempDir scratch;
  const auto out_path = scratch / "stdout";
  const auto err_path = scratch / "stderr";
  const std::string command = std::string("'") + SCINCUS_EXECUTABLE + "' " + arguments + " >'" +
                              out_path.string() + "' 2>'" + err_path.string() + "' </dev/null";
  const int status = std::system(command.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = read_file(out_path);
  result.err = read_file(err_path);
  return result;
}

// A path quoted for the shell command line run_scincus builds. Appended piecewise: GCC 12 warns
// falsely (-Wrestrict) on "'" + std::string.
inline std::string quoted(const std::filesystem::path& path) {
  std::string text(1, '\'');
  text.append(path.string()).push_back('\'');
  return text;
}

// Number of lines in a text (a one-line error is one line).
inline int line_count(const std::string& text) {
  int lines = 0;
  for (char c : text) lines += c == '\n';
  if (!text.empty() && text.back() != '\n') ++lines;
  return lines;
}

inline std::filesystem::path shared_data_dir() { return SCINCUS_SHARED_DATA_DIR; }
inline std::filesystem::path source_dir() { return SCINCUS_SOURCE_DIR; }

}  // namespace scincus::testing

// Skips the test, saying why, when a shared recording is absent.
#define SCINCUS_REQUIRE_SHARED(relative)                                                  \
  do {                                                                                   \
    if (!std::filesystem::exists(scincus::testing::shared_data_dir() / (relative))) {     \
      GTEST_SKIP() << "shared recording " << (relative) << " is absent (../shared/data)"; \
    }                                                                                    \
  } while (0)
