#pragma once
/// \file
/// NPY format version 1.0 (numpy's .npy), little-endian float32 and int32 2-D arrays in C order.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>

namespace seqsim {

using MatrixXfRowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

using MatrixXiRowMajor = Eigen::Matrix<std::int32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Writes \p matrix as '<f4' with shape (rows, cols), atomically. \throw OutputError.
void write_npy(const std::string& path, const MatrixXfRowMajor& matrix);
/// Writes \p matrix as '<i4' with shape (rows, cols), atomically. \throw OutputError.
void write_npy_int32(const std::string& path, const MatrixXiRowMajor& matrix);

class AtomicFile;

/// A '<f4' N x D array written a row at a time, N known only at the end (a run's feature table,
/// written while frames finish). Nothing appears at the path before commit(): the rows go to
/// AtomicFile's temporary beside it, and commit() completes the shape in the header (written
/// at the start with room for any shape) and renames it into place. A writer destroyed without
/// commit() removes its temporary.
class NpyRowWriter {
 public:
  /// \throw OutputError when the temporary file cannot be created.
  NpyRowWriter(std::string path, Eigen::Index cols);
  ~NpyRowWriter();
  NpyRowWriter(const NpyRowWriter&) = delete;
  NpyRowWriter& operator=(const NpyRowWriter&) = delete;

  /// Appends one row of cols() values, written through to the file (where read_row() finds it).
  /// \throw OutputError with the system's reason when the write fails (a full disk).
  void append(const float* row);
  /// Reads back row \p row (< rows()) into \p values (cols() floats), from the file, also after
  /// finish() and commit(). Safe to call from several threads at once, but not while append() runs.
  /// \throw OutputError when the file cannot be read there.
  void read_row(Eigen::Index row, float* values) const;
  Eigen::Index rows() const { return rows_; }
  Eigen::Index cols() const { return cols_; }
  /// Completes the temporary file (the shape in its header) without renaming it; no row may
  /// follow. \throw OutputError with the system's reason (a full disk: "No space left on device").
  void finish();
  /// finish() unless done, then renames into place. \throw OutputError.
  void commit();

 private:
  std::unique_ptr<AtomicFile> file_;
  int read_fd_ = -1;  // the temporary file, opened for read_row (it follows the file's rename)
  int read_error_ = 0;  // errno of that open when it failed
  Eigen::Index cols_ = 0, rows_ = 0;
  bool finished_ = false;
};

/// A 2-D '<f4' NPY file in C order read a block of rows at a time, for a table larger than
/// memory (a long run's feature table). Not for several threads at once.
class NpyRowReader {
 public:
  /// \throw InputError as read_npy (another type: "expected a 2-D little-endian float32 array").
  explicit NpyRowReader(const std::string& path);
  ~NpyRowReader();
  Eigen::Index rows() const { return rows_; }
  Eigen::Index cols() const { return cols_; }
  /// Rows [first, first + count) into \p values (count x cols() floats). \throw InputError.
  void read_rows(Eigen::Index first, Eigen::Index count, float* values);

 private:
  struct File;
  std::string path_;
  std::unique_ptr<File> file_;
  Eigen::Index rows_ = 0, cols_ = 0;
};

/// Reads a 2-D '<f4' or '<f8' NPY file in C order (the files seqsim writes, and numpy's defaults).
/// \throw InputError when the file is missing or not such an array.
MatrixXfRowMajor read_npy(const std::string& path);

/// Reads a 2-D '<i4' NPY file in C order. \throw InputError as read_npy.
MatrixXiRowMajor read_npy_int32(const std::string& path);

}  // namespace seqsim
