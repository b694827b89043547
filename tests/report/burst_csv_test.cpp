// The burst CSV against a table written out by hand in the test: one column per Burst field in
// visit_fields order, the channel by name, an unassigned cycle empty, times to 9 digits.
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "report/burst_csv.hpp"

namespace scincus::report {
namespace {

TEST(BurstCsv, OneColumnPerFieldChannelByNameCycleEmptyWhereUnassigned) {
  core::Burst a;
  a.channel = 1;
  a.cycle = 3;
  a.onset_s = 12.3456789012;
  a.offset_s = 12.5;
  a.duration_s = a.offset_s - a.onset_s;
  a.area = 0.25;
  a.intensity = 0.25 / a.duration_s;
  a.normalized_intensity = 4.0;
  a.peak = 2.0;
  a.median_frequency_hz = 120.5;
  core::Burst b = a;
  b.channel = 5;  // beyond the names: its index
  b.cycle.reset();
  b.open = true;
  b.median_frequency_hz = std::numeric_limits<double>::quiet_NaN();
  const CsvTable table = burst_csv({a, b}, {"left 0.3", "right 0.5"});
  const std::vector<std::string> headers = {"channel",    "cycle",
                                            "onset_s",    "offset_s",
                                            "duration_s", "area",
                                            "intensity",  "normalized_intensity",
                                            "peak",       "median_frequency_hz",
                                            "open",       "open_onset"};
  EXPECT_EQ(table.headers, headers);
  ASSERT_EQ(table.rows.size(), 2u);
  EXPECT_EQ(table.rows[0][0], "right 0.5");
  EXPECT_EQ(table.rows[0][1], "3");
  EXPECT_EQ(table.rows[0][2], "12.3456789");
  EXPECT_EQ(table.rows[0][9], "120.5");
  EXPECT_EQ(table.rows[0][10], "0");
  EXPECT_EQ(table.rows[1][0], "5");
  EXPECT_EQ(table.rows[1][1], "");
  EXPECT_EQ(table.rows[1][9], "");  // NaN: a missing value
  EXPECT_EQ(table.rows[1][10], "1");
}

}  // namespace
}  // namespace scincus::report
