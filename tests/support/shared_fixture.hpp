#pragma once
// A folder of expensive test inputs (a rendered trial and its analysis) made once per build of
// the scincus executable and shared by every test process that asks for it. CTest runs each test
// in its own process, so a suite-level set-up alone would redo the work once per test.
//
// The folder lives in the build tree (SCINCUS_TEST_CACHE_DIR) and carries a stamp of the
// executable it was made with (size and modification time); a rebuilt executable remakes it.
// Processes running in parallel serialize on a lock file, so the work is done once.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>

#include "tests/support/test_support.hpp"

namespace scincus::testing {

class SharedFixture {
 public:
  // make(folder) fills the empty folder and returns "" on success or what went wrong.
  using Maker = std::function<std::string(const std::filesystem::path&)>;

  SharedFixture(const std::string& name, const Maker& make)
      : path_(std::filesystem::path(SCINCUS_TEST_CACHE_DIR) / name) {
    std::filesystem::create_directories(path_.parent_path());
    const std::string lock_path = path_.string() + ".lock";
    const int lock = ::open(lock_path.c_str(), O_CREAT | O_RDWR, 0644);
    if (lock < 0 || ::flock(lock, LOCK_EX) != 0) {
      error_ = "cannot lock " + lock_path;
      if (lock >= 0) ::close(lock);
      return;
    }
    const std::string stamp = executable_stamp();
    if (read_file(path_ / "stamp") != stamp) {
      std::error_code ignored;
      std::filesystem::remove_all(path_, ignored);
      std::filesystem::create_directories(path_);
      error_ = make(path_);
      if (error_.empty()) write_file(path_ / "stamp", stamp);  // only a complete folder is stamped
    }
    ::flock(lock, LOCK_UN);
    ::close(lock);
  }

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  static std::string executable_stamp() {
    const std::filesystem::path executable = SCINCUS_EXECUTABLE;
    std::error_code ec;
    const auto size = std::filesystem::file_size(executable, ec);
    const auto time = std::filesystem::last_write_time(executable, ec);
    return std::to_string(size) + " " + std::to_string(time.time_since_epoch().count());
  }

  std::filesystem::path path_;
  std::string error_;
};

}  // namespace scincus::testing
