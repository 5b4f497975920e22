#pragma once
/// \file
/// One descriptor's vectors by matrix row, as a neighbour search holds them: in memory up to a
/// budget of bytes, and past it read back, when a row is needed, from where the run wrote them
/// (its feature table, RunConfig::read_feature_row). So a run of many frames with large vectors
/// (a rotation-searched histogram: 770 KB a frame as doubles) needs memory only for its first
/// rows; the rest cost a read of the feature table each time a pair with them is measured, which
/// the operating system's page cache serves while the table fits in it.
///
/// The rows read back are the rows written: a run rounds its vectors to float32 before it keeps
/// or writes them, so a vector read back is the same vector, bit for bit.

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <limits>
#include <vector>

namespace seqsim {

class VectorRows {
 public:
  /// Reads back row \p row (which push_back() was given with a vector) into \p values, as floats.
  using Reader = std::function<void(std::size_t row, float* values)>;

  /// Everything in memory.
  VectorRows() = default;
  /// Rows in memory while their doubles come to at most \p memory_bytes together; later ones are
  /// read back through \p reader (when \p reader is empty, everything stays in memory).
  VectorRows(double memory_bytes, Reader reader) : budget_(memory_bytes), reader_(std::move(reader)) {}
  /// Rows held as the caller decides (push_back(vector, hold)), the others read back through \p reader.
  explicit VectorRows(Reader reader) : reader_(std::move(reader)) {}
  /// Every vector of \p vectors, in memory.
  explicit VectorRows(std::vector<Eigen::VectorXd> vectors);

  /// The next row: \p vector empty for a frame the descriptor could not describe. A row past the
  /// budget must already be readable through the reader.
  void push_back(Eigen::VectorXd vector);
  /// The next row, held when \p hold (the caller's budget; once a row is not held, no later row
  /// is). A row not held must already be readable through the reader.
  void push_back(Eigen::VectorXd vector, bool hold);

  std::size_t size() const { return sizes_.size(); }
  /// Whether row \p i has a vector.
  bool described(std::size_t i) const { return sizes_[i] > 0; }
  /// Row \p i: a reference to the vector in memory, or the vector read back into \p scratch
  /// (and a reference to it). Empty when the row has none.
  const Eigen::VectorXd& row(std::size_t i, Eigen::VectorXd& scratch) const;
  /// The rows held in memory, and how many bytes their doubles take.
  std::size_t rows_in_memory() const { return vectors_.size(); }
  /// The rows with a vector that is not held (read back when needed).
  std::size_t described_rows_not_held() const { return not_held_; }
  double bytes_in_memory() const { return bytes_; }

 private:
  double budget_ = std::numeric_limits<double>::infinity();
  Reader reader_;
  std::vector<Eigen::VectorXd> vectors_;  // the first rows, held (empty where not described)
  std::vector<Eigen::Index> sizes_;       // by row: the vector's length, 0 when not described
  std::size_t not_held_ = 0;
  double bytes_ = 0.0;
};

}  // namespace seqsim
