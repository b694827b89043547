// The HTML report: escaping, links that resolve, CSV quoting, and a headless Chromium render.
#include "report/html.hpp"

#include <cstdlib>

#include <gtest/gtest.h>

#include "report/csv.hpp"
#include "report/gnuplot.hpp"
#include "tests/report/image_checks.hpp"
#include "tests/support/test_support.hpp"

namespace scincus::report {
namespace {

HtmlReport sample_report() {
  HtmlReport report;
  report.title = "Trial <1> & co";
  report.summary = {"animal A"};
  HtmlSection section;
  section.title = "Phase lag";
  section.paragraphs = {"lag > 0 when the onset follows maximal convexity"};
  section.tables = {{"Comparison",
                     {"s (SVL)", "lag"},
                     {{"0.3", "0.1"}, {"0.5", "0.05"}},
                     "tables/comparison.csv"}};
  section.figures = {{"figures/f.png", "figures/f.svg", "figures/f.gp", "phase lag"}};
  report.sections = {section};
  report.settings = {{"phase", {{"peak_window_cycles", 0.3}}}, {"medium", "glass"}};
  return report;
}

TEST(Html, EscapesAndListsLinks) {
  const std::string html = render_html(sample_report());
  EXPECT_NE(html.find("Trial &lt;1&gt; &amp; co"), std::string::npos);
  EXPECT_NE(html.find("phase.peak_window_cycles"), std::string::npos);
  const auto links = html_links(html);
  EXPECT_EQ(links, (std::vector<std::string>{"tables/comparison.csv", "figures/f.png",
                                             "figures/f.svg", "figures/f.gp"}));
  EXPECT_EQ(html_escape("a\"b'"), "a&quot;b&#39;");
}

TEST(Csv, QuotesWhereNeeded) {
  CsvTable table{{"name", "value"}, {{"a,b", "1"}, {"say \"hi\"", ""}}};
  EXPECT_EQ(csv_text(table), "name,value\n\"a,b\",1\n\"say \"\"hi\"\"\",\n");
  EXPECT_EQ(cell(std::nan("")), "");
  EXPECT_EQ(cell(0.125), "0.125");
}

// Writes a small report with a real figure into dir.
void write_sample(const std::filesystem::path& dir) {
  Figure figure;
  figure.name = "f";
  Panel panel;
  panel.title = "test";
  Series series;
  series.x = {0, 1, 2, 3};
  series.y = {0, 1, 0, 1};
  panel.series = {series};
  figure.panels = {panel};
  const auto files = render_figure(dir / "figures", figure);
  ASSERT_TRUE(files.rendered) << files.message;
  write_csv(dir / "tables/comparison.csv", {{"s", "lag"}, {{"0.3", "0.1"}}});
  write_html(dir / "index.html", sample_report());
}

TEST(Html, EveryLinkResolves) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  scincus::testing::TempDir dir;
  write_sample(dir.path());
  const auto html = scincus::testing::read_file(dir / "index.html");
  for (const auto& link : html_links(html)) {
    EXPECT_TRUE(std::filesystem::exists(dir.path() / link)) << link;
  }
}

TEST(Html, RendersInHeadlessChromium) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  if (std::system("command -v chromium >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "chromium is not installed (apt-get install -y chromium)";
  }
  scincus::testing::TempDir dir;
  write_sample(dir.path());
  const auto profile = dir / "profile";
  const auto shot = dir / "shot.png";
  const std::string flags =
      "--headless --no-sandbox --disable-gpu --disable-background-networking "
      "--disable-component-update --disable-sync --no-first-run --window-size=1000,900 "
      "--user-data-dir='" +
      profile.string() + "'";
  const std::string shot_command = "chromium " + flags + " --screenshot='" + shot.string() +
                                   "' 'file://" + (dir / "index.html").string() +
                                   "' >/dev/null 2>&1";
  ASSERT_EQ(std::system(shot_command.c_str()), 0);
  EXPECT_GT(report::testing::png_grey_sd(shot), 5.0);  // text, tables and the figure drew
}

}  // namespace
}  // namespace scincus::report
