#pragma once
/// \file
/// Which clip each row of a distance matrix belongs to, and where in the clip it is.

#include <string>
#include <vector>

namespace seqsim {

/// Rows of a run's matrices grouped into clips. Rows of one clip are in playback order; a
/// clip's rows need not be contiguous in the matrix.
struct ClipLayout {
  std::vector<std::string> clip_names;  ///< in order of first appearance
  std::vector<int> clip_of_row;          ///< index into clip_names
  std::vector<int> frame_of_row;         ///< frame_in_clip of the row's frame
  std::vector<std::vector<int>> rows_of_clip;  ///< rows of each clip in playback order

  int rows() const { return static_cast<int>(clip_of_row.size()); }
  /// The row played right after \p row in its clip, -1 at the clip's end.
  int next_row(int row) const;
  /// The row \p offset rows after (or before, when negative) \p row in its clip's playback
  /// order, -1 outside it. Frames that failed are not rows: playback steps over them.
  int row_at_offset(int row, int offset) const;
  /// The row of the frame \p offset frames after (or before) \p row's frame in its clip
  /// (frame_in_clip + offset), -1 when that frame is missing (it failed) or outside the clip:
  /// the time offset, for filters that compare frames the same time apart.
  int row_at_frame_offset(int row, int offset) const;
  /// The largest frame_in_clip difference within a clip (0 for clips of one frame).
  int longest_clip_span() const;

  /// From parallel lists: the clip name and frame-in-clip of each matrix row.
  static ClipLayout from_rows(const std::vector<std::string>& clip_names_of_rows,
                              const std::vector<int>& frame_in_clip_of_rows);
  /// All rows in one clip named \p name, in row order.
  static ClipLayout single_clip(int rows, const std::string& name = "clip");

 private:
  std::vector<int> position_in_clip_;  // index of the row within rows_of_clip[clip]
  friend struct ClipLayoutBuilder;
};

}  // namespace seqsim
