// Figures: the data, script, PNG and SVG written beside each other; renderings are real images.
#include "report/gnuplot.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/units.hpp"
#include "tests/report/image_checks.hpp"
#include "tests/support/test_support.hpp"

namespace scincus::report {
namespace {

using report::testing::png_grey_sd;
using report::testing::png_signature;
using report::testing::svg_elements;

Panel sine_panel() {
  Panel panel;
  panel.title = "phase lag vs position";
  panel.x_label = "s (SVL)";
  panel.y_label = "lag (cycles); onset after maximal convexity > 0";
  Series measured;
  measured.title = "measured mean ± SD";
  measured.style = SeriesStyle::errorbars;
  Series model;
  model.title = "RFT";
  model.style = SeriesStyle::lines;
  for (int i = 0; i < 5; ++i) {
    measured.x.push_back(0.3 + 0.2 * i);
    measured.y.push_back(0.1 - 0.05 * i);
    measured.y_error.push_back(0.02);
    measured.labels.push_back("n=" + std::to_string(4 + i));
  }
  for (int i = 0; i <= 50; ++i) {
    model.x.push_back(0.3 + 0.016 * i);
    model.y.push_back(0.1 - 0.25 * 0.016 * i);
  }
  panel.series = {measured, model};
  panel.shades = {{0.45, 0.55, "#dddddd"}};
  panel.notes = {"sign: lag > 0 when the onset follows maximal convexity"};
  return panel;
}

bool gnuplot_or_skip() {
  return gnuplot_available();
}

TEST(Figures, LinePlotRendersToPngAndSvgWithScript) {
  if (!gnuplot_or_skip()) GTEST_SKIP() << "gnuplot is not installed";
  scincus::testing::TempDir dir;
  Figure figure;
  figure.name = "phase_lag";
  figure.panels = {sine_panel()};
  const auto files = render_figure(dir.path(), figure);
  ASSERT_TRUE(files.rendered) << files.message;
  EXPECT_TRUE(png_signature(files.png));
  EXPECT_GT(png_grey_sd(files.png), 5.0);  // a blank white canvas has SD 0
  EXPECT_GT(svg_elements(files.svg), 10);
  // The script is self-contained: rerunning it from its folder reproduces the renderings.
  std::filesystem::remove(files.png);
  const std::string rerun = "cd '" + dir.path().string() + "' && gnuplot phase_lag.gp";
  ASSERT_EQ(std::system(rerun.c_str()), 0);
  EXPECT_TRUE(png_signature(files.png));
  const std::string script = scincus::testing::read_file(files.script);
  EXPECT_NE(script.find("phase_lag.dat"), std::string::npos);
  EXPECT_NE(script.find("pngcairo"), std::string::npos);
  // The panel's note is a line under its title, not a label on the data.
  EXPECT_NE(script.find("\\nsign: lag > 0 when the onset follows maximal convexity\""),
            std::string::npos)
      << script;
  EXPECT_EQ(script.find("at graph 0.02"), std::string::npos) << script;
}

TEST(Figures, StackedPanelsAndEmptySeries) {
  if (!gnuplot_or_skip()) GTEST_SKIP() << "gnuplot is not installed";
  scincus::testing::TempDir dir;
  Figure figure;
  figure.name = "stacked";
  Panel empty;
  empty.title = "nothing measured";
  Series nan_only;
  nan_only.x = {std::nan("")};
  nan_only.y = {1.0};
  empty.series = {nan_only};
  Panel traces = sine_panel();
  traces.series[1].second_axis = true;
  traces.y2_label = "kappa (1/m)";
  figure.panels = {traces, empty, sine_panel()};
  const auto files = render_figure(dir.path(), figure);
  ASSERT_TRUE(files.rendered) << files.message;
  EXPECT_GT(png_grey_sd(files.png), 5.0);
}

TEST(Figures, HeatmapOfAField) {
  if (!gnuplot_or_skip()) GTEST_SKIP() << "gnuplot is not installed";
  scincus::testing::TempDir dir;
  core::Field field;
  field.name = "curvature";
  field.sign_convention = core::kCurvatureSign;
  for (int i = 0; i < 100; ++i) field.times_s.push_back(i * 0.01);
  for (int j = 0; j < 20; ++j) field.positions_s_m.push_back(j * 0.005);
  field.values.resize(100, 20);
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 20; ++j) {
      field.values(i, j) = 40.0 * std::sin(core::kTwoPi * (3.0 * i * 0.01 - j * 0.05));
    }
  }
  Figure figure;
  figure.name = "curvature_space_time";
  figure.heatmap = Heatmap{&field, "curvature", "time (s)", "s (mm)", "kappa (1/m)"};
  const auto files = render_figure(dir.path(), figure);
  ASSERT_TRUE(files.rendered) << files.message;
  EXPECT_GT(png_grey_sd(files.png), 10.0);
  EXPECT_GT(svg_elements(files.svg), 100);
}

// Stacked panels about 200 px high: at most 4 tick intervals (the test computes the round step
// for each data range by hand), the legend below the axes, the caption as the multiplot's title.
TEST(Figures, StackedPanelsGetFewRoundTicksAndACaptionOffTheData) {
  Figure figure;
  figure.name = "stacked_ticks";
  figure.caption = "shaded: detected bursts";
  for (double amplitude : {170.0, 0.00018, 3.0}) {
    Panel panel;
    Series trace;
    trace.title = "trace";
    Series second;
    second.second_axis = true;
    for (int i = 0; i <= 100; ++i) {
      trace.x.push_back(0.01 * i);
      trace.y.push_back(amplitude * std::sin(0.3 * i));
      second.x.push_back(0.01 * i);
      second.y.push_back(40.0 * std::cos(0.3 * i));
    }
    panel.series = {trace, second};
    figure.panels.push_back(panel);
  }
  const std::string script = gnuplot_script(figure, {});
  // 2 × 170 / 4 = 85 → 100; 2 × 0.00018 / 4 = 9e-5 → 1e-4; 6 / 4 = 1.5 → 2; y2: 80 / 4 → 20.
  EXPECT_NE(script.find("set ytics 100\n"), std::string::npos) << script;
  EXPECT_NE(script.find("set ytics 0.0001\n"), std::string::npos) << script;
  EXPECT_NE(script.find("set ytics 2\n"), std::string::npos) << script;
  EXPECT_NE(script.find("set y2tics 20\n"), std::string::npos) << script;
  EXPECT_NE(script.find("set multiplot layout 3,1 title \"shaded: detected bursts\""),
            std::string::npos);
  EXPECT_NE(script.find("set key outside below"), std::string::npos);
  EXPECT_NE(script.find("set encoding utf8"), std::string::npos);
}

TEST(Figures, MissingGnuplotIsReportedNotThrown) {
  scincus::testing::TempDir dir;
  Figure figure;
  figure.name = "x";
  figure.panels = {sine_panel()};
  RenderOptions options;
  options.gnuplot = "/nonexistent/gnuplot";
  const auto files = render_figure(dir.path(), figure, options);
  EXPECT_FALSE(files.rendered);
  EXPECT_FALSE(files.message.empty());
  EXPECT_TRUE(std::filesystem::exists(files.script));  // the script is still there to run later
}

TEST(Figures, BadNameIsAnInputError) {
  Figure figure;
  figure.name = "../escape";
  EXPECT_THROW(gnuplot_script(figure, {}), core::InputError);
}

}  // namespace
}  // namespace scincus::report
