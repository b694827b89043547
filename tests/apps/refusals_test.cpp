// Refusals through the executable: the commands that write a folder (synth xray, dem
// export-lammps, bench accuracy) follow the output-folder rule — a user's file of the same name as
// an output is never replaced, exit 2 — and rerun into their own earlier output; sizes that cannot
// fit in memory (rft, synth xray) are refused before allocation with the setting, the estimate and
// the limit named; an unknown subcommand is named with the valid ones.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <string>

#include "tests/support/test_support.hpp"

namespace scincus {
namespace {

using testing::quoted;
using testing::run_scincus;

constexpr char kSmallXray[] = " --frames 12 --size 64x64 --markers 3 --fps 100 --frequency 3";

// A scene LAMMPS can express and a bed of three grains for it (no settling needed).
constexpr char kScene[] = R"([container]
size_m = [0.02, 0.01, 0.03]
[[species]]
name = "glass"
diameter_m = 0.002
density_kg_m3 = 2500.0
k = 1e6
[gravity]
[run]
duration_s = 0.001
)";
constexpr char kBed[] =
    "x,y,z,r\n0.005,0.005,0.001,0.001\n0.01,0.005,0.001,0.001\n"
    "0.015,0.005,0.001,0.001\n";

// The user's file beside the folder's name: after a refusal, the folder holds exactly what it held.
void expect_refused_and_untouched(const testing::CommandResult& result,
                                  const std::filesystem::path& folder,
                                  const std::map<std::string, std::string>& before) {
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_EQ(testing::line_count(result.err), 1) << result.err;
  EXPECT_NE(result.err.find(folder.string()), std::string::npos) << result.err;
  EXPECT_NE(result.err.find(".scincus-manifest"), std::string::npos) << result.err;
  EXPECT_EQ(testing::snapshot_files(folder), before);
  // No staging folder left beside it.
  for (const auto& entry : std::filesystem::directory_iterator(folder.parent_path())) {
    EXPECT_EQ(entry.path().filename().string().find(".staging-"), std::string::npos)
        << entry.path();
  }
}

TEST(OutputFolderRule, SynthXrayLeavesAUsersFileOfTheSameNameAlone) {
  testing::TempDir dir;
  const auto folder = dir / "mine";
  std::filesystem::create_directories(folder);
  testing::write_file(folder / "truth.json", "{\"my\": \"measurements\"}\n");
  const auto before = testing::snapshot_files(folder);
  expect_refused_and_untouched(run_scincus("synth xray --out " + quoted(folder) + kSmallXray),
                               folder, before);
}

TEST(OutputFolderRule, SynthXrayRerunsIntoItsOwnOutput) {
  testing::TempDir dir;
  const auto folder = dir / "video";
  const auto first = run_scincus("synth xray --out " + quoted(folder) + kSmallXray);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_TRUE(std::filesystem::exists(folder / ".scincus-manifest"));
  // A file the user adds later is kept; the outputs are replaced.
  testing::write_file(folder / "notes.txt", "seed 1 looked fine\n");
  const auto second = run_scincus("synth xray --out " + quoted(folder) + kSmallXray + " --seed 2");
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(testing::read_file(folder / "notes.txt"), "seed 1 looked fine\n");
  EXPECT_NE(testing::read_file(folder / "trial.h5").size(), 0u);
  EXPECT_NE(testing::read_file(folder / "truth.json").find("\"seed\": 2"), std::string::npos);
}

TEST(OutputFolderRule, DemExportLammpsLeavesAUsersFileOfTheSameNameAlone) {
  testing::TempDir dir;
  testing::write_file(dir / "scene.toml", kScene);
  testing::write_file(dir / "bed.csv", kBed);
  const auto folder = dir / "deck";
  std::filesystem::create_directories(folder);
  testing::write_file(folder / "in.scincus", "# my hand-tuned LAMMPS input\n");
  const auto before = testing::snapshot_files(folder);
  const std::string command = "dem export-lammps " + quoted(dir / "scene.toml") + " --bed " +
                              quoted(dir / "bed.csv") + " --out " + quoted(folder);
  expect_refused_and_untouched(run_scincus(command), folder, before);
}

TEST(OutputFolderRule, DemExportLammpsRefusesTheFolderHoldingTheScene) {
  testing::TempDir dir;
  testing::write_file(dir / "scene.toml", kScene);
  testing::write_file(dir / "bed.csv", kBed);
  const auto before = testing::snapshot_files(dir.path());
  const auto result = run_scincus("dem export-lammps " + quoted(dir / "scene.toml") + " --bed " +
                                  quoted(dir / "bed.csv") + " --out " + quoted(dir.path()));
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find("scene.toml"), std::string::npos) << result.err;
  EXPECT_EQ(testing::snapshot_files(dir.path()), before);
}

TEST(OutputFolderRule, DemExportLammpsRerunsIntoItsOwnOutput) {
  testing::TempDir dir;
  testing::write_file(dir / "scene.toml", kScene);
  testing::write_file(dir / "bed.csv", kBed);
  const auto folder = dir / "deck";
  const std::string command = "dem export-lammps " + quoted(dir / "scene.toml") + " --bed " +
                              quoted(dir / "bed.csv") + " --out " + quoted(folder);
  const auto first = run_scincus(command);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  for (const char* name : {"in.scincus", "data.bed", "scene.toml", "scincus_lammps.toml"})
    EXPECT_TRUE(std::filesystem::exists(folder / name)) << name;
  // What LAMMPS writes there (its log) is not scincus's: a re-export leaves it alone.
  testing::write_file(folder / "log.lammps", "LAMMPS (2 Aug 2023)\n");
  const auto second = run_scincus(command + " --steps 7");
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(testing::read_file(folder / "log.lammps"), "LAMMPS (2 Aug 2023)\n");
  EXPECT_NE(testing::read_file(folder / "scincus_lammps.toml").find("steps = 7"),
            std::string::npos);
}

// The refusal comes before any sweep runs (quick); the rerun is tested with the full page in
// tests/report/accuracy_page_test.cpp.
TEST(OutputFolderRule, BenchAccuracyLeavesAUsersPageAloneBeforeAnySweepRuns) {
  testing::TempDir dir;
  const auto folder = dir / "docs";
  std::filesystem::create_directories(folder);
  testing::write_file(folder / "ACCURACY.md", "# my own accuracy notes\n");
  const auto before = testing::snapshot_files(folder);
  const auto start = std::chrono::steady_clock::now();
  expect_refused_and_untouched(run_scincus("bench accuracy --quick --out " + quoted(folder)),
                               folder, before);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
}

void expect_memory_refusal(const std::string& arguments, const std::string& setting) {
  const auto start = std::chrono::steady_clock::now();
  const auto result = run_scincus(arguments + " --max-memory 1G");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_EQ(testing::line_count(result.err), 1) << result.err;
  for (const std::string& part :
       {setting, std::string("memory"), std::string("set by --max-memory"), std::string("1 GiB")}) {
    EXPECT_NE(result.err.find(part), std::string::npos) << part << " in " << result.err;
  }
  EXPECT_EQ(result.err.find("bad_alloc"), std::string::npos) << result.err;
  EXPECT_LT(seconds, 10.0) << "refused before allocating";
}

TEST(MemoryEstimate, RftRefusesAnAbsurdSamplingBeforeAllocating) {
  expect_memory_refusal("rft --elements 100000 --gauss-points 16 --phases 100000",
                        "--elements = 100000");
  expect_memory_refusal("rft --phases 100000 --elements 20000 --gauss-points 16",
                        "--phases = 100000");
  expect_memory_refusal(
      "rft sweep --from 0.1 --to 0.3 --steps 3 --elements 100000 --gauss-points 16 "
      "--phases 100000",
      "--elements = 100000");
}

TEST(MemoryEstimate, SynthXrayRefusesAbsurdFramesBeforeAllocating) {
  testing::TempDir dir;
  expect_memory_refusal("synth xray --out " + quoted(dir / "x") + " --frames 2000000000",
                        "--frames = 2000000000");
  EXPECT_FALSE(std::filesystem::exists(dir / "x"));
}

TEST(UnknownSubcommand, TheWordAndTheValidSubcommandsAreNamed) {
  const auto top = run_scincus("analyse x");
  EXPECT_EQ(top.exit_code, 2) << top.err;
  EXPECT_EQ(testing::line_count(top.err), 1) << top.err;
  for (const char* part :
       {"'analyse'", "info", "synth", "analyze", "batch", "bench", "did you mean analyze?"}) {
    EXPECT_NE(top.err.find(part), std::string::npos) << part << " in " << top.err;
  }
  const auto nested = run_scincus("synth xrya --out x");
  EXPECT_EQ(nested.exit_code, 2) << nested.err;
  for (const char* part : {"'xrya'", "scincus synth", "xray", "emg", "trial"}) {
    EXPECT_NE(nested.err.find(part), std::string::npos) << part << " in " << nested.err;
  }
  const auto none = run_scincus("dem");
  EXPECT_EQ(none.exit_code, 2) << none.err;
  EXPECT_NE(none.err.find("needs a subcommand"), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("export-lammps"), std::string::npos) << none.err;
}

}  // namespace
}  // namespace scincus
