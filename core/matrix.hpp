#pragma once
// Dense row-major matrices: rows are the slow index, as in the HDF5 datasets they are written to
// (frames × markers, channels × samples, times × positions).
#include <Eigen/Core>

namespace scincus::core {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMatrixF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace scincus::core
