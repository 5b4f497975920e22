#pragma once
/// \file
/// NPY format version 1.0 (numpy's .npy), little-endian float32 and int32 2-D arrays in C order.

#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace seqsim {

using MatrixXfRowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

using MatrixXiRowMajor = Eigen::Matrix<std::int32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Writes \p matrix as '<f4' with shape (rows, cols), atomically. \throw OutputError.
void write_npy(const std::string& path, const MatrixXfRowMajor& matrix);
/// Writes \p matrix as '<i4' with shape (rows, cols), atomically. \throw OutputError.
void write_npy_int32(const std::string& path, const MatrixXiRowMajor& matrix);

/// Reads a 2-D '<f4' or '<f8' NPY file in C order (the files seqsim writes, and numpy's defaults).
/// \throw InputError when the file is missing or not such an array.
MatrixXfRowMajor read_npy(const std::string& path);

/// Reads a 2-D '<i4' NPY file in C order. \throw InputError as read_npy.
MatrixXiRowMajor read_npy_int32(const std::string& path);

}  // namespace seqsim
