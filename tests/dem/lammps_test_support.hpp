#pragma once
// Running LAMMPS from the dem/lammps tests: whether `lmp` (and `mpirun`) exist, running an exported
// deck in its folder on N ranks, and the small scenes the tests share.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace scincus::testing {

inline bool on_path(const std::string& program) {
  const std::string command = "command -v " + program + " >/dev/null 2>&1";
  return std::system(command.c_str()) == 0;
}

// Runs `lmp -in in.scincus` (through mpirun for ranks > 1) in dir; returns the exit status.
inline int run_lammps(const std::filesystem::path& dir, int ranks = 1) {
  std::string launcher;
  if (ranks > 1) {
    // Root in CI containers; oversubscribe: the machine may have fewer free cores than ranks.
    launcher = "mpirun --allow-run-as-root --oversubscribe -np " + std::to_string(ranks) + " ";
  }
  const std::string command = "cd '" + dir.string() + "' && OMP_NUM_THREADS=1 " + launcher +
                              "lmp -in in.scincus -log log.lammps -screen none -nocite "
                              ">lmp.out 2>&1 </dev/null";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace scincus::testing

#define SCINCUS_REQUIRE_LAMMPS()                                                             \
  do {                                                                                       \
    if (!scincus::testing::on_path("lmp")) {                                                 \
      GTEST_SKIP() << "LAMMPS (`lmp`) is not installed: scripts/setup.sh installs Debian's " \
                      "lammps";                                                              \
    }                                                                                        \
  } while (0)

#define SCINCUS_REQUIRE_MPIRUN()                                                          \
  do {                                                                                    \
    if (!scincus::testing::on_path("mpirun")) {                                           \
      GTEST_SKIP() << "`mpirun` is not installed (Debian's lammps pulls in openmpi-bin)"; \
    }                                                                                     \
  } while (0)
