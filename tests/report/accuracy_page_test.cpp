// docs/ACCURACY.md generation: the page writer on a constructed sweep, and `scincus bench
// accuracy --quick` end to end (every module's sweep runs, converges where theory says it must,
// and its figure is a real image).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include <nlohmann/json.hpp>

#include "report/accuracy_page.hpp"
#include "tests/report/image_checks.hpp"
#include "tests/support/test_support.hpp"

namespace scincus::report {
namespace {

core::AccuracySweep constructed_sweep() {
  core::AccuracySweep sweep;
  sweep.module = "demo";
  sweep.title = "a second-order method";
  sweep.error_label = "error";
  sweep.cost_label = "ms";
  sweep.reference = "the exact answer";
  sweep.details = "demo.md";
  for (int k = 1; k <= 4; ++k) {
    const double h = std::pow(0.5, k);
    sweep.points.push_back({"h = " + std::to_string(h), h * h, 1.0 / h, k == 3});
  }
  sweep.points.push_back({"exact | pipe", 0.0, 32.0, false});  // zero error: table only
  return sweep;
}

TEST(AccuracyPage, MarkdownListsEveryPointAndMarksTheDefault) {
  AccuracyPageInput input;
  input.sweeps = {constructed_sweep()};
  input.command = "scincus bench accuracy --out x";
  input.machine = "test";
  const std::string page = accuracy_markdown(input);
  EXPECT_NE(page.find("## demo"), std::string::npos);
  EXPECT_NE(page.find("figures/accuracy_demo.png"), std::string::npos);
  EXPECT_NE(page.find("tables/accuracy_demo_1.csv"), std::string::npos);
  EXPECT_NE(page.find("h = 0.125000 **(default)**"), std::string::npos) << page;
  EXPECT_NE(page.find("exact \\| pipe"), std::string::npos) << "a '|' must not split the row";
  // One table row per point.
  std::size_t rows = 0;
  for (auto pos = page.find("\n| h = "); pos != std::string::npos;
       pos = page.find("\n| h = ", pos + 1))
    ++rows;
  EXPECT_EQ(rows, 4u);
}

TEST(AccuracyPage, FigureKeepsZeroErrorsOffTheLogAxis) {
  const Figure figure = accuracy_figure({constructed_sweep()});
  ASSERT_EQ(figure.panels.size(), 1u);
  const Panel& panel = figure.panels[0];
  EXPECT_TRUE(panel.log_x && panel.log_y);
  std::size_t drawn = 0;
  for (const auto& series : panel.series) {
    for (double y : series.y) EXPECT_GT(y, 0.0);
    drawn += series.y.size();
  }
  EXPECT_EQ(drawn, 4u);
  EXPECT_NE(gnuplot_script(figure, {}).find("set logscale y"), std::string::npos);
}

TEST(BenchAccuracy, QuickRunWritesAPageWithAFigurePerModuleAndConvergentSweeps) {
  if (!gnuplot_available())
    GTEST_SKIP() << "gnuplot is not installed (scripts/setup.sh installs it)";
  scincus::testing::TempDir dir;
  // A first run into a new folder; then the rerun into it replaces the page scincus wrote there
  // (listed in its .scincus-manifest) and leaves a file the user added alone.
  const auto first = scincus::testing::run_scincus("bench accuracy --quick --out " +
                                                   scincus::testing::quoted(dir.path()));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  ASSERT_TRUE(std::filesystem::exists(dir / ".scincus-manifest"));
  scincus::testing::write_file(dir / "ACCURACY.md", "earlier page\n");
  scincus::testing::write_file(dir / "other.md", "not ours\n");
  const auto result = scincus::testing::run_scincus("bench accuracy --quick --json --out " +
                                                    scincus::testing::quoted(dir.path()));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto json = nlohmann::json::parse(result.out);
  std::map<std::string, std::vector<nlohmann::json>> by_title;
  for (const auto& sweep : json.at("sweeps")) {
    ASSERT_GE(sweep.at("points").size(), 3u) << sweep.at("title");
    int defaults = 0;
    for (const auto& point : sweep.at("points")) {
      ASSERT_TRUE(point.at("error").is_number()) << sweep.at("title") << " " << point;
      ASSERT_TRUE(point.at("cost").is_number()) << sweep.at("title") << " " << point;
      EXPECT_GE(point.at("error").get<double>(), 0.0);
      EXPECT_GT(point.at("cost").get<double>(), 0.0);
      defaults += point.at("default").get<bool>();
    }
    EXPECT_EQ(defaults, 1) << "each sweep marks the setting scincus uses: " << sweep.at("title");
    by_title[sweep.at("module").get<std::string>()].push_back(sweep);
  }
  for (const char* module : {"tracking", "emg", "rft_model", "dem"}) {
    ASSERT_TRUE(by_title.count(module)) << module;
    const auto png = dir / "figures" / (std::string("accuracy_") + module + ".png");
    EXPECT_TRUE(testing::png_signature(png)) << png;
    EXPECT_GT(testing::png_grey_sd(png), 5.0) << png << " looks blank";
    EXPECT_GT(testing::svg_elements(dir / "figures" / (std::string("accuracy_") + module + ".svg")),
              20);
  }
  // Theory that could fail: the time-step error of a second-order integrator falls as dt shrinks
  // (Hertz reference), and the RFT quadrature error falls with the node count (fine-grid
  // reference).
  const auto& dem_points = by_title.at("dem").front().at("points");
  EXPECT_LT(dem_points.back().at("error").get<double>(),
            0.1 * dem_points.front().at("error").get<double>());
  const auto& rft_points = by_title.at("rft_model").front().at("points");
  EXPECT_LT(rft_points[3].at("error").get<double>(), rft_points[0].at("error").get<double>());
  // The page replaced the earlier one; a file that is not the page's was left alone.
  const std::string page = scincus::testing::read_file(dir / "ACCURACY.md");
  EXPECT_EQ(page.find("earlier page"), std::string::npos);
  EXPECT_NE(page.find("## dem"), std::string::npos);
  EXPECT_EQ(scincus::testing::read_file(dir / "other.md"), "not ours\n");
}

TEST(BenchAccuracy, AnOutputThatIsAFileIsAnErrorAndIsLeftAlone) {
  scincus::testing::TempDir dir;
  scincus::testing::write_file(dir / "taken", "a file\n");
  const auto result = scincus::testing::run_scincus("bench accuracy --quick --out " +
                                                    scincus::testing::quoted(dir / "taken"));
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.err.find("taken"), std::string::npos) << result.err;
  EXPECT_EQ(scincus::testing::read_file(dir / "taken"), "a file\n");
}

}  // namespace
}  // namespace scincus::report
