// DeepLabCut HDF5 import. No pandas here, so the test writes both of pandas' to_hdf layouts with
// the HDF5 C API, following pandas' documented storers: "table" (a PyTables table: compound rows
// {index, values_block_0[ncols]}, columns in the pickled attribute non_index_axes) and "fixed"
// (axis0_level/label MultiIndex, axis1 index, block0_values). Reference: the layouts as pandas
// (io/pytables.py) writes them; a file from a real DeepLabCut run would make this stronger.
#include <hdf5.h>

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "tests/support/test_support.hpp"
#include "tracking/point_import.hpp"

namespace scincus::tracking {
namespace {

using scincus::testing::TempDir;

void string_attribute(hid_t object, const char* name, const std::string& bytes) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, bytes.size());
  H5Tset_strpad(type, H5T_STR_NULLPAD);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attribute = H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attribute, type, bytes.data());
  H5Aclose(attribute);
  H5Sclose(space);
  H5Tclose(type);
}

// Columns (scorer S): snout x, y, likelihood; tail x, y, likelihood. Two frames.
const double kValues[2][6] = {{10.5, 20.5, 0.99, 30.0, 40.0, 0.2},
                              {11.5, 21.5, 0.95, NAN, NAN, 0.0}};

void write_table_file(const std::string& path, const std::string& pickled) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t group = H5Gcreate2(file, "/df_with_missing", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  struct Row {
    std::int64_t index;
    double values[6];
  };
  const hsize_t width[1] = {6};
  const hid_t array = H5Tarray_create2(H5T_NATIVE_DOUBLE, 1, width);
  const hid_t type = H5Tcreate(H5T_COMPOUND, sizeof(Row));
  H5Tinsert(type, "index", HOFFSET(Row, index), H5T_NATIVE_INT64);
  H5Tinsert(type, "values_block_0", HOFFSET(Row, values), array);
  const hsize_t rows[1] = {2};
  const hid_t space = H5Screate_simple(1, rows, nullptr);
  const hid_t table =
      H5Dcreate2(group, "table", type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  Row data[2];
  for (int r = 0; r < 2; ++r) {
    data[r].index = r;
    for (int c = 0; c < 6; ++c) data[r].values[c] = kValues[r][c];
  }
  H5Dwrite(table, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  string_attribute(table, "non_index_axes", pickled);
  H5Dclose(table);
  H5Sclose(space);
  H5Tclose(type);
  H5Tclose(array);
  H5Gclose(group);
  H5Fclose(file);
}

void write_strings(hid_t group, const char* name, const std::vector<std::string>& values) {
  std::size_t size = 1;
  for (const auto& v : values) size = std::max(size, v.size());
  std::string buffer(values.size() * size, '\0');
  for (std::size_t i = 0; i < values.size(); ++i)
    buffer.replace(i * size, values[i].size(), values[i]);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, size);
  const hsize_t dims[1] = {values.size()};
  const hid_t space = H5Screate_simple(1, dims, nullptr);
  const hid_t set = H5Dcreate2(group, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data());
  H5Dclose(set);
  H5Sclose(space);
  H5Tclose(type);
}

void write_numbers(hid_t group, const char* name, hid_t type, const void* data,
                   std::vector<hsize_t> dims) {
  const hid_t space = H5Screate_simple(int(dims.size()), dims.data(), nullptr);
  const hid_t set = H5Dcreate2(group, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  H5Dclose(set);
  H5Sclose(space);
}

void write_fixed_file(const std::string& path) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t group = H5Gcreate2(file, "/df_with_missing", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  // Column MultiIndex: levels hold the unique names, labels the code of each column.
  write_strings(group, "axis0_level0", {"S"});
  write_strings(group, "axis0_level1", {"snout", "tail"});
  write_strings(group, "axis0_level2", {"likelihood", "x", "y"});
  const std::int8_t scorer[6] = {0, 0, 0, 0, 0, 0}, part[6] = {0, 0, 0, 1, 1, 1},
                    coord[6] = {1, 2, 0, 1, 2, 0};
  write_numbers(group, "axis0_label0", H5T_NATIVE_INT8, scorer, {6});
  write_numbers(group, "axis0_label1", H5T_NATIVE_INT8, part, {6});
  write_numbers(group, "axis0_label2", H5T_NATIVE_INT8, coord, {6});
  const std::int64_t index[2] = {0, 1};
  write_numbers(group, "axis1", H5T_NATIVE_INT64, index, {2});
  write_numbers(group, "block0_values", H5T_NATIVE_DOUBLE, kValues, {2, 6});
  H5Gclose(group);
  H5Fclose(file);
}

void expect_example(const PixelTracks& tracks) {
  ASSERT_EQ(tracks.frames(), 2);
  ASSERT_EQ(tracks.markers(), 2);
  EXPECT_EQ(tracks.method, "dlc");
  EXPECT_DOUBLE_EQ(tracks.x_px(0, 0), 10.5);
  EXPECT_DOUBLE_EQ(tracks.y_px(1, 0), 21.5);
  EXPECT_FLOAT_EQ(tracks.quality(0, 1), 0.2f);  // likelihood kept as quality
  EXPECT_TRUE(std::isnan(tracks.x_px(1, 1)));
}

ImportOptions dlc() {
  ImportOptions options;
  options.format = PointFormat::dlc;
  return options;
}

// Protocol 0, as PyTables pickles attributes.
const char* kTextPickle =
    "(lp0\n(I1\n(lp1\n"
    "(VS\np2\nVsnout\np3\nVx\np4\ntp5\na(g2\ng3\nVy\np6\ntp7\na(g2\ng3\nVlikelihood\np8\ntp9\na"
    "(g2\nVtail\np10\ng4\ntp11\na(g2\ng10\ng6\ntp12\na(g2\ng10\ng8\ntp13\na"
    "tp14\na.";

TEST(DlcHdf5, TableLayoutTextPickle) {
  TempDir dir;
  const auto path = (dir / "videoDLC.h5").string();
  write_table_file(path, kTextPickle);
  expect_example(import_points(path, dlc()));
  auto options = dlc();
  options.body_parts = {"tail"};
  EXPECT_DOUBLE_EQ(import_points(path, options).x_px(0, 0), 30.0);
  options.body_parts = {"vent"};
  EXPECT_THROW(import_points(path, options), core::InputError);
}

TEST(DlcHdf5, TableLayoutBinaryPickle) {
  TempDir dir;
  const auto path = (dir / "videoDLC.h5").string();
  // Protocol 4: [ (1, [ ('S','snout','x'), ('S','snout','y'), ('S','snout','likelihood'),
  //                     ('S','tail','x'), ('S','tail','y'), ('S','tail','likelihood') ]) ]
  std::string p = "\x80\x04]\x94K\x01]\x94(\x8c\x01S\x94\x8c\x05snout\x94\x8c\x01x\x94\x87\x94";
  p += "h\x02h\x03\x8c\x01y\x94\x87\x94h\x02h\x03\x8c\x0alikelihood\x94\x87\x94";
  p += "h\x02\x8c\x04tail\x94h\x04\x87\x94h\x02h\x0ah\x06\x87\x94h\x02h\x0ah\x08\x87\x94";
  p += "e\x86\x94"
       "a.";
  write_table_file(path, p);
  expect_example(import_points(path, dlc()));
}

TEST(DlcHdf5, FixedLayout) {
  TempDir dir;
  const auto path = (dir / "CollectedData.h5").string();
  write_fixed_file(path);
  expect_example(import_points(path, dlc()));
}

TEST(DlcHdf5, NotADeepLabCutFile) {
  TempDir dir;
  const auto path = (dir / "other.h5").string();
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  H5Fclose(file);
  EXPECT_THROW(import_points(path, dlc()), core::InputError);
  EXPECT_THROW(import_points(dir / "missing.h5", dlc()), core::InputError);
}

}  // namespace
}  // namespace scincus::tracking
