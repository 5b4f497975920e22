#pragma once
/// \file
/// Reading a finished run directory back (frames.csv, run.json, the matrices): the one reader
/// that eval, transitions and path use. Strict: every malformed field is an InputError naming
/// the file, and the line for frames.csv. See docs/output-formats.md for the files.

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "seqsim/core/axis.hpp"
#include "seqsim/core/frame_status.hpp"
#include "seqsim/io/npy.hpp"

namespace seqsim {

/// One row of frames.csv.
struct RunFrame {
  std::size_t line = 0;  ///< line of frames.csv the row starts on
  std::string path;      ///< the frame file as recorded (see RunIndex::frame_path)
  std::string clip;      ///< "." when frames.csv has no clip column
  int frame_in_clip = 0;  ///< the row's position in frames.csv when it has no such column
  FrameStatus status = FrameStatus::Failed;
  long matrix_row = -1;  ///< -1: not in the matrices
};

/// A descriptor's entry in run.json.
struct RunDescriptorFiles {
  std::string name;      ///< a plain name (no path separator)
  std::string matrix;    ///< file name relative to the run directory; empty in a --neighbors run
  std::string neighbors;           ///< a --neighbors run's N x K rows; empty in a dense run
  std::string neighbor_distances;  ///< and their distances
  std::string features;  ///< likewise; empty when run.json names none
  std::string metric;    ///< as recorded ("l2", ...); empty when run.json names none
  /// Parameter values in their --param text form (a list joined by commas), in run.json order.
  std::vector<std::pair<std::string, std::string>> parameters;
};

/// What run.json and frames.csv say about a finished run.
struct RunIndex {
  std::string directory;
  std::string frames_csv_path;
  std::string run_json_path;
  std::vector<RunDescriptorFiles> descriptors;
  std::optional<Axis> up;         ///< run.json "up_axis", when recorded
  std::string working_directory;  ///< run.json "working_directory": where relative frame paths start
  std::vector<RunFrame> frames;   ///< every row of frames.csv, in file order
  /// frames index of each matrix row: rows 0..N-1 each appear once, on frames with status ok.
  std::vector<std::size_t> row_frames;

  std::size_t rows() const { return row_frames.size(); }
  const RunFrame& frame_of_row(std::size_t row) const { return frames[row_frames[row]]; }
  /// The frame file of \p frame as a path that works from any current directory: a relative
  /// path is taken against the run's working directory when run.json records one.
  std::string frame_path(const RunFrame& frame) const;
};

/// Reads run.json and frames.csv of \p directory (matrices are read on demand).
/// \throw InputError naming the file (and line) of any missing or malformed part.
RunIndex read_run_index(const std::string& directory);

/// The N x N distance matrix of descriptor \p d (N = run.rows()), checked: square, N rows,
/// no negative or infinite entry (NaN marks a pair a descriptor could not measure).
/// \throw InputError naming the file.
/// \throw InputError also for a --neighbors run, saying that it has lists, not matrices.
MatrixXfRowMajor read_run_matrix(const RunIndex& run, std::size_t d);

/// A --neighbors run's lists of descriptor \p d.
struct RunNeighbors {
  MatrixXiRowMajor rows;        ///< N x K, -1 pads
  MatrixXfRowMajor distances;   ///< N x K, NaN beside -1
};
/// Reads and checks them: N rows, entries other rows or -1, distances finite and not negative
/// (NaN beside -1). \throw InputError naming the file.
RunNeighbors read_run_neighbors(const RunIndex& run, std::size_t d);

}  // namespace seqsim
