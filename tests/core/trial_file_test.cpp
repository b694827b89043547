// Round trips of every core type through the trial file, units and provenance attributes, files
// written by other tools (plain datasets), and malformed datasets named in the error.
#include "core/trial_file.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "tests/support/test_support.hpp"

namespace scincus::core {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

MarkerTracks sample_tracks() {
  MarkerTracks tracks;
  tracks.resize(4, 3);
  for (int f = 0; f < 4; ++f) {
    for (int m = 0; m < 3; ++m) {
      tracks.x_m(f, m) = 0.01 * f - 0.02 * m;
      tracks.y_m(f, m) = 0.001 * (f + m);
      tracks.quality(f, m) = 0.5f + 0.1f * float(m);
    }
  }
  tracks.x_m(2, 1) = kNaN;  // a missing detection
  tracks.y_m(2, 1) = kNaN;
  tracks.quality(2, 1) = 0.0f;
  tracks.fps = 250.0;
  tracks.time_offset_s = 0.004;
  tracks.method = "centroid";
  return tracks;
}

TEST(TrialFile, RoundTripsEveryCoreType) {
  testing::TempDir dir;
  const auto path = dir / "trial.h5";

  TrialMeta meta{"sf01", "t3", "2026-12-13", 0.062, 0.1, "glass 0.3 mm", 0.05, "notes"};
  XrayInfo xray{"video.avi", 250.0, 7000.0, 500, 512, 480, 0.0};
  const MarkerTracks tracks = sample_tracks();
  WaveParameters wave;
  wave.amplitude_m = {0.004, 1e-5};
  wave.lambda_m = {0.02, 2e-4};
  wave.f_hz = {2.5, 0.01};
  wave.eta = {0.52, kNaN};
  wave.r2 = 0.97;
  wave.frames = 500;
  wave.markers = 10;
  Field curvature;
  curvature.name = "curvature";
  curvature.units = "1/m";
  curvature.sign_convention = kCurvatureSign;
  curvature.times_s = {0.0, 0.004};
  curvature.positions_s_m = {0.01, 0.02, 0.03};
  curvature.values = RowMatrix::Random(2, 3);
  curvature.values(1, 2) = kNaN;
  EmgRecording emg;
  emg.channels = {{"L0.3", Side::left, 0.3}, {"R0.5", Side::right, 0.5}, {"trigger", {}, {}}};
  emg.samples = RowMatrix::Random(3, 100);
  emg.fs_hz = 2000.0;
  emg.time_offset_s = -0.1;
  BurstTable bursts(2);
  bursts[0] = {0, 1, 0.1, 0.2, 0.1, 0.3, 3.0, 4.0, 7.0, 120.0, false, true};
  bursts[1] = {1, std::nullopt, 0.5, 0.9, 0.4, 0.8, 2.0, kNaN, 5.0, kNaN, true, false};
  PhaseLagTable lags = {{0.018, 0.3, Side::left, 7, 0.12, 0.03, 0.1, std::nullopt},
                        {0.031, 0.5, Side::right, 0, kNaN, kNaN, std::nullopt, -0.2}};

  {
    TrialOutput output(path, /*keep_existing=*/false);
    write_meta(output.file(), meta);
    write_xray(output.file(), xray);
    write_tracks(output.file(), tracks);
    write_wave(output.file(), wave);
    write_field(output.file(), trial_paths::kKinematics, curvature);
    write_emg(output.file(), emg);
    write_bursts(output.file(), bursts);
    write_phase_lags(output.file(), lags);
    output.commit();
  }

  const Hdf5File file = open_trial(path);
  const TrialMeta meta2 = read_meta(file);
  EXPECT_EQ(meta2.animal, "sf01");
  EXPECT_EQ(meta2.medium, "glass 0.3 mm");
  EXPECT_DOUBLE_EQ(meta2.svl_m, 0.062);
  const XrayInfo xray2 = read_xray(file);
  EXPECT_EQ(xray2.frame_count, 500);
  EXPECT_DOUBLE_EQ(xray2.px_per_m, 7000.0);

  const MarkerTracks tracks2 = read_tracks(file);
  ASSERT_EQ(tracks2.frames(), 4);
  ASSERT_EQ(tracks2.markers(), 3);
  EXPECT_FALSE(tracks2.present(2, 1));
  EXPECT_TRUE(tracks2.present(2, 2));
  EXPECT_DOUBLE_EQ(tracks2.x_m(3, 2), tracks.x_m(3, 2));
  EXPECT_FLOAT_EQ(tracks2.quality(1, 2), tracks.quality(1, 2));
  EXPECT_EQ(tracks2.method, "centroid");
  EXPECT_DOUBLE_EQ(tracks2.fps, 250.0);

  const WaveParameters wave2 = read_wave(file);
  EXPECT_DOUBLE_EQ(wave2.lambda_m.se, 2e-4);
  EXPECT_TRUE(std::isnan(wave2.eta.se));
  EXPECT_EQ(wave2.markers, 10);

  const Field curvature2 = read_field(file, trial_paths::kKinematics, "curvature");
  EXPECT_EQ(curvature2.units, "1/m");
  EXPECT_EQ(curvature2.sign_convention, kCurvatureSign);
  EXPECT_TRUE(std::isnan(curvature2.values(1, 2)));
  EXPECT_DOUBLE_EQ(curvature2.values(0, 1), curvature.values(0, 1));

  const EmgRecording emg2 = read_emg(file);
  ASSERT_EQ(emg2.channel_count(), 3);
  EXPECT_EQ(emg2.channels[1].name, "R0.5");
  EXPECT_EQ(emg2.channels[1].side, Side::right);
  EXPECT_FALSE(emg2.channels[2].side.has_value());
  EXPECT_FALSE(emg2.channels[2].s_svl.has_value());
  EXPECT_DOUBLE_EQ(emg2.samples(2, 99), emg.samples(2, 99));
  EXPECT_DOUBLE_EQ(emg2.time_offset_s, -0.1);

  const BurstTable bursts2 = read_bursts(file);
  ASSERT_EQ(bursts2.size(), 2u);
  EXPECT_EQ(bursts2[0].cycle, 1);
  EXPECT_FALSE(bursts2[1].cycle.has_value());
  EXPECT_TRUE(bursts2[1].open);
  EXPECT_TRUE(bursts2[0].open_onset);
  EXPECT_TRUE(std::isnan(bursts2[1].normalized_intensity));

  const PhaseLagTable lags2 = read_phase_lags(file);
  ASSERT_EQ(lags2.size(), 2u);
  EXPECT_EQ(lags2[1].side, Side::right);
  EXPECT_FALSE(lags2[1].predicted_rft.has_value());
  EXPECT_DOUBLE_EQ(*lags2[1].predicted_dem, -0.2);
  EXPECT_EQ(lags2[0].n_cycles, 7);

  // Every dataset carries units; every group carries the version and the command line.
  for (const auto& entry : file.walk()) {
    if (entry.is_group) {
      EXPECT_TRUE(file.has_attribute(entry.path, "scincus_version")) << entry.path;
      EXPECT_TRUE(file.has_attribute(entry.path, "command_line")) << entry.path;
    } else {
      EXPECT_FALSE(entry.info.units.empty()) << entry.path;
    }
  }
  EXPECT_EQ(check_trial_schema(file).size(), 7u);
}

TEST(TrialFile, KeepsEarlierGroupsWhenAStepAddsItsOwn) {
  testing::TempDir dir;
  const auto path = dir / "trial.h5";
  {
    TrialOutput output(path, false);
    write_tracks(output.file(), sample_tracks());
    output.commit();
  }
  {
    TrialOutput output(path);  // keep_existing
    WaveParameters wave;
    wave.f_hz = {3.0, 0.1};
    write_wave(output.file(), wave);
    output.commit();
  }
  const Hdf5File file = open_trial(path);
  EXPECT_TRUE(file.exists(trial_paths::kMarkers));
  EXPECT_DOUBLE_EQ(read_wave(file).f_hz.value, 3.0);
}

// A file as h5py would write it: plain datasets, no units, no scincus attributes.
void write_plain_file(const std::filesystem::path& path, hsize_t last_dim, bool strings) {
  hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hid_t xray = H5Gcreate2(file, "/xray", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  hid_t scalar = H5Screate(H5S_SCALAR);
  hid_t fps = H5Acreate2(xray, "fps", H5T_IEEE_F64LE, scalar, H5P_DEFAULT, H5P_DEFAULT);
  const double fps_value = 100.0;
  H5Awrite(fps, H5T_NATIVE_DOUBLE, &fps_value);
  hid_t tracking = H5Gcreate2(file, "/tracking", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  hsize_t dims[3] = {5, 2, last_dim};
  hid_t space = H5Screate_simple(3, dims, nullptr);
  if (strings) {
    hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, 4);
    hid_t dataset =
        H5Dcreate2(file, "/tracking/markers", type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dclose(dataset);
    H5Tclose(type);
  } else {
    std::vector<double> values(5 * 2 * last_dim);
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = 0.001 * double(i);
    values[2] = kNaN;
    hid_t dataset = H5Dcreate2(file, "/tracking/markers", H5T_IEEE_F64LE, space, H5P_DEFAULT,
                               H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    H5Dclose(dataset);
  }
  H5Sclose(space);
  H5Aclose(fps);
  H5Sclose(scalar);
  H5Gclose(tracking);
  H5Gclose(xray);
  H5Fclose(file);
}

TEST(TrialFile, ReadsPlainDatasetsWrittenByOtherTools) {
  testing::TempDir dir;
  const auto path = dir / "plain.h5";
  write_plain_file(path, 2, false);
  const Hdf5File file = open_trial(path);
  const MarkerTracks tracks = read_tracks(file);
  EXPECT_EQ(tracks.frames(), 5);
  EXPECT_EQ(tracks.markers(), 2);
  EXPECT_DOUBLE_EQ(tracks.fps, 100.0);  // from /xray, where this file keeps it
  EXPECT_FALSE(tracks.present(0, 1));   // x of frame 0, marker 1 is NaN
  EXPECT_FLOAT_EQ(tracks.quality(0, 0), 1.0f);
  EXPECT_THROW(read_wave(file), InputError);  // no kinematics: named, not crashed
}

TEST(TrialFile, NamesADatasetOfTheWrongShapeOrType) {
  testing::TempDir dir;
  const auto shape_path = dir / "shape.h5";
  write_plain_file(shape_path, 3, false);
  try {
    read_tracks(open_trial(shape_path));
    FAIL() << "wrong shape accepted";
  } catch (const InputError& error) {
    EXPECT_EQ(error.file(), shape_path.string());
    EXPECT_EQ(error.field(), "/tracking/markers");
    EXPECT_NE(std::string(error.what()).find("dimension 2 = 3"), std::string::npos);
  }
  const auto type_path = dir / "type.h5";
  write_plain_file(type_path, 2, true);
  try {
    read_tracks(open_trial(type_path));
    FAIL() << "string dataset accepted";
  } catch (const InputError& error) {
    EXPECT_EQ(error.field(), "/tracking/markers");
    EXPECT_NE(error.expected().find("numeric"), std::string::npos);
  }
}

TEST(TrialFile, RejectsMissingDirectoryAndNonHdf5Inputs) {
  testing::TempDir dir;
  EXPECT_THROW(open_trial(dir / "absent.h5"), InputError);
  EXPECT_THROW(open_trial(dir.path()), InputError);
  std::ofstream(dir / "text.h5") << "not hdf5\n";
  try {
    open_trial(dir / "text.h5");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(error.expected().find("not an HDF5 file"), std::string::npos);
  }
}

}  // namespace
}  // namespace scincus::core
