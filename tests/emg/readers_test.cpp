// EMG readers on small constructed files of every supported format, and their error messages.
#include <gtest/gtest.h>

#include <fstream>

#include "core/error.hpp"
#include "core/trial_file.hpp"
#include "emg/readers.hpp"
#include "tests/support/test_support.hpp"

namespace scincus::emg {
namespace {

using testing::TempDir;

std::filesystem::path write(const TempDir& dir, const std::string& name, const std::string& text) {
  const auto path = dir / name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string error_of(const std::filesystem::path& path, std::optional<double> fs = {}) {
  try {
    read_emg_file(path, fs);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Readers, CsvWithTimeColumn) {
  TempDir dir;
  const auto path =
      write(dir, "a.csv", "time_s,left_03,left_05\n0.5,1,2\n0.501,3,4\n0.502,5,6e-1\n");
  const auto r = read_emg_file(path);
  EXPECT_EQ(r.format, InputFormat::csv);
  EXPECT_NEAR(r.recording.fs_hz, 1000.0, 1e-6);
  EXPECT_DOUBLE_EQ(r.recording.time_offset_s, 0.5);
  ASSERT_EQ(r.recording.channel_count(), 2);
  EXPECT_EQ(r.recording.channels[1].name, "left_05");
  EXPECT_DOUBLE_EQ(r.recording.samples(1, 2), 0.6);
}

TEST(Readers, CsvWithoutTimeNeedsFs) {
  TempDir dir;
  const auto path = write(dir, "a.csv", "EMG1,EMG2\n1,2\n3,4\n");
  EXPECT_NE(error_of(path).find("--fs"), std::string::npos);
  const auto r = read_emg_file(path, 2000.0);
  EXPECT_EQ(r.recording.fs_hz, 2000.0);
  EXPECT_EQ(r.recording.sample_count(), 2);
}

TEST(Readers, HeaderlessTimeValueCrlfExponent) {
  TempDir dir;
  const auto path = write(dir, "emg.csv", "1E-3,0\r\n0.002,-0.02197\r\n0.003,-1.465E-2\r\n");
  const auto r = read_emg_file(path);
  EXPECT_EQ(r.format, InputFormat::headerless_csv);
  EXPECT_NEAR(r.recording.fs_hz, 1000.0, 1e-6);
  EXPECT_DOUBLE_EQ(r.recording.time_offset_s, 0.001);
  EXPECT_DOUBLE_EQ(r.recording.samples(0, 2), -0.01465);
}

TEST(Readers, BiosppyText) {
  TempDir dir;
  const auto path =
      write(dir, "emg.txt",
            "# Simple Text Format\n# Sampling Rate (Hz):= 1000.00\n# Resolution:= 12\n"
            "# Labels:= EMG\n2034\n2011\n2055.0\n");
  const auto r = read_emg_file(path);
  EXPECT_EQ(r.format, InputFormat::biosppy_text);
  EXPECT_EQ(r.recording.fs_hz, 1000.0);
  EXPECT_EQ(r.recording.channels[0].name, "EMG");
  EXPECT_EQ(r.recording.samples(0, 2), 2055.0);
  const auto bad = write(dir, "bad.txt", "# Sampling Rate (Hz):= 1000\n# Labels:= EMG\n1\n2x\n");
  const std::string message = error_of(bad);
  EXPECT_NE(message.find("line 4, column 1"), std::string::npos) << message;
  EXPECT_NE(message.find("2x"), std::string::npos) << message;
}

TEST(Readers, ViconDevices) {
  TempDir dir;
  const auto path =
      write(dir, "analogs.csv",
            "Devices,,,,\r\n2000,,,,\r\n,,Imported EMG,,\r\nFrame,Sub Frame,1,EMG1,IM EMG12\r\n"
            ",,V,V,V\r\n1,0,0.1,-2.61E-05,1\r\n1,1,0.2,3.80E-06,2\r\n1,2,0.3,1e-5,3\r\n");
  const auto r = read_emg_file(path);
  EXPECT_EQ(r.format, InputFormat::vicon_devices);
  EXPECT_EQ(r.recording.fs_hz, 2000.0);
  ASSERT_EQ(r.recording.channel_count(), 3);
  EXPECT_EQ(r.recording.channels[2].name, "IM EMG12");
  EXPECT_DOUBLE_EQ(r.recording.samples(1, 0), -2.61e-5);
  auto rec = r.recording;
  select_channels(rec, {"IM EMG12", "EMG1"}, path.string());
  EXPECT_EQ(rec.channels[0].name, "IM EMG12");
  EXPECT_DOUBLE_EQ(rec.samples(1, 1), 3.8e-6);
  try {
    select_channels(rec, {"EMG9"}, path.string());
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), "--channels");
    EXPECT_EQ(e.value(), "EMG9");
  }
}

TEST(Readers, NonNumericCellNamesLineAndColumn) {
  TempDir dir;
  const auto path = write(dir, "a.csv", "time,EMG1,EMG2\n0,1,2\n0.001,3,abc\n");
  const std::string message = error_of(path);
  EXPECT_NE(message.find("line 3, column 3 (EMG2)"), std::string::npos) << message;
  EXPECT_NE(message.find("abc"), std::string::npos) << message;
  EXPECT_NE(message.find("a.csv"), std::string::npos) << message;
  const auto short_row = write(dir, "b.csv", "time,EMG1,EMG2\n0,1,2\n0.001,3\n");
  EXPECT_NE(error_of(short_row).find("line 3"), std::string::npos) << error_of(short_row);
  const auto uneven = write(dir, "c.csv", "time,EMG1\n0,1\n0.001,3\n0.005,3\n");
  EXPECT_NE(error_of(uneven).find("uniform"), std::string::npos) << error_of(uneven);
}

TEST(Readers, TrialFileRoundTrip) {
  TempDir dir;
  core::EmgRecording rec;
  rec.fs_hz = 1000;
  rec.samples = core::RowMatrix::Random(2, 50);
  rec.channels = {{"a", core::Side::left, 0.3}, {"b", core::Side::left, 0.5}};
  {
    core::TrialOutput out(dir / "t.h5", false);
    core::write_emg(out.file(), rec);
    out.commit();
  }
  const auto r = read_emg_file(dir / "t.h5");
  EXPECT_EQ(r.format, InputFormat::trial);
  EXPECT_EQ(r.recording.samples, rec.samples);
  EXPECT_EQ(r.recording.channels[1].s_svl.value(), 0.5);
}

TEST(Readers, ChannelMapLengthMustMatch) {
  core::EmgRecording rec;
  rec.fs_hz = 1000;
  rec.samples = core::RowMatrix::Zero(2, 10);
  rec.channels = {{"a", {}, {}}, {"b", {}, {}}};
  EXPECT_THROW(apply_channel_map(rec, {0.3, 0.5, 0.7}, core::Side::left), core::InputError);
  apply_channel_map(rec, {0.3, 0.5}, core::Side::right);
  EXPECT_EQ(rec.channels[1].side, core::Side::right);
  TempDir dir;
  const auto map =
      write(dir, "map.toml", "[[channel]]\nname = \"b\"\nside = \"left\"\ns_svl = 0.9\n");
  apply_channel_map_file(rec, map);
  EXPECT_EQ(rec.channels[1].s_svl.value(), 0.9);
  EXPECT_EQ(rec.channels[1].side, core::Side::left);
}

TEST(Readers, RecordingCsvRoundTrip) {
  TempDir dir;
  core::EmgRecording rec;
  rec.fs_hz = 4000;
  rec.samples = core::RowMatrix::Random(3, 100) * 1e-5;
  rec.channels = {{"ch1", {}, {}}, {"ch2", {}, {}}, {"ch3", {}, {}}};
  const auto path = write(dir, "r.csv", recording_csv_text(rec));
  const auto r = read_emg_file(path);
  EXPECT_NEAR(r.recording.fs_hz, 4000, 1e-6);
  // 7 significant digits are written (constructed: relative error ≤ 5e-8).
  for (std::ptrdiff_t i = 0; i < rec.samples.size(); ++i) {
    EXPECT_NEAR(r.recording.samples.data()[i], rec.samples.data()[i], 1e-12);
  }
}

}  // namespace
}  // namespace scincus::emg
