// The executable's own surface: --help, --version, `scincus info`, and bad input reported on one
// line with a non-zero exit code, never a crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/trial_file.hpp"
#include "tests/support/test_support.hpp"

namespace scincus {
namespace {

using testing::run_scincus;

std::filesystem::path write_small_trial(const testing::TempDir& dir) {
  const auto path = dir / "trial.h5";
  core::TrialOutput output(path, false);
  core::MarkerTracks tracks;
  tracks.resize(3, 2);
  tracks.x_m.setConstant(0.01);
  tracks.y_m.setConstant(0.002);
  tracks.fps = 100;
  core::write_tracks(output.file(), tracks);
  core::TrialMeta meta;
  meta.animal = "a1";
  core::write_meta(output.file(), meta);
  output.commit();
  return path;
}

void expect_one_line_error(const testing::CommandResult& result, const std::string& names) {
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_EQ(testing::line_count(result.err), 1) << result.err;
  EXPECT_NE(result.err.find("scincus: error: "), std::string::npos) << result.err;
  EXPECT_NE(result.err.find(names), std::string::npos) << result.err;
  EXPECT_TRUE(result.out.empty()) << result.out;
}

TEST(Cli, HelpAndVersion) {
  const auto help = run_scincus("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("info"), std::string::npos);
  const auto version = run_scincus("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find("scincus 0."), std::string::npos);
  EXPECT_NE(run_scincus("").exit_code, 0);  // a subcommand is required
  EXPECT_NE(run_scincus("no-such-command").exit_code, 0);
}

TEST(Cli, InfoListsGroupsShapesAndUnits) {
  testing::TempDir dir;
  const auto trial = write_small_trial(dir);
  const auto text = run_scincus("info '" + trial.string() + "'");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("/tracking/markers"), std::string::npos);
  EXPECT_NE(text.out.find("3 x 2 x 2"), std::string::npos);
  EXPECT_NE(text.out.find("[m]"), std::string::npos);

  const auto json = run_scincus("info --json '" + trial.string() + "'");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto document = nlohmann::json::parse(json.out);
  bool found = false;
  for (const auto& dataset : document["datasets"]) {
    if (dataset["path"] == "/tracking/markers") {
      found = true;
      EXPECT_EQ(dataset["units"], "m");
      EXPECT_EQ(dataset["shape"], nlohmann::json::array({3, 2, 2}));
    }
  }
  EXPECT_TRUE(found);
  EXPECT_NE(std::find(document["groups"].begin(), document["groups"].end(), "/meta"),
            document["groups"].end());
}

TEST(Cli, BadTrialFilesGiveOneLineErrors) {
  testing::TempDir dir;
  expect_one_line_error(run_scincus("info '" + (dir / "absent.h5").string() + "'"), "absent.h5");
  expect_one_line_error(run_scincus("info '" + dir.path().string() + "'"), "is a directory");

  std::ofstream(dir / "notes.h5") << "just text\n";
  expect_one_line_error(run_scincus("info '" + (dir / "notes.h5").string() + "'"),
                        "not an HDF5 file");

  const auto trial = write_small_trial(dir);
  const auto size = std::filesystem::file_size(trial);
  const auto truncated = dir / "truncated.h5";
  std::filesystem::copy_file(trial, truncated);
  std::filesystem::resize_file(truncated, size / 2);
  expect_one_line_error(run_scincus("info '" + truncated.string() + "'"), "truncated.h5");
}

TEST(Cli, DatasetOfTheWrongShapeIsNamed) {
  testing::TempDir dir;
  const auto path = dir / "bad.h5";
  {
    core::TrialOutput output(path, false);
    std::vector<double> values(12, 0.0);
    output.file().write_doubles("/tracking/markers", values.data(), {2, 2, 3}, "m");
    output.commit();
  }
  expect_one_line_error(run_scincus("info '" + path.string() + "'"), "/tracking/markers");
}

}  // namespace
}  // namespace scincus
