#pragma once
// DeepLabCut's HDF5 output: a pandas DataFrame with MultiIndex columns (scorer, [individuals,]
// bodyparts, coords) written by DataFrame.to_hdf, in either of pandas' two layouts:
//   fixed — a group with axis0_level<i>/axis0_label<i> (the column MultiIndex), axis1 (the row
//           index) and block0_values (the numbers), block0_items_* naming the block's columns;
//   table — a PyTables table (compound dataset `table` with fields index and values_block_0) whose
//           column names sit in the pickled attribute non_index_axes.
// Read with the HDF5 C API; no Python involved.
#include <filesystem>
#include <string>
#include <vector>

namespace scincus::tracking {

struct DlcHdf5Column {
  std::string individual;  // empty for single-animal files
  std::string bodypart;
  std::string coord;  // x, y or likelihood
};

struct DlcTableData {
  std::vector<DlcHdf5Column> columns;
  std::vector<std::vector<double>> rows;  // frames × columns
};

// Throws core::InputError naming the file and the object when the layout is not recognized.
DlcTableData read_dlc_hdf5_table(const std::filesystem::path& path);

}  // namespace scincus::tracking
