#include "seqsim/transitions/clip_layout.hpp"

#include <algorithm>
#include <numeric>

#include "seqsim/core/error.hpp"

namespace seqsim {

struct ClipLayoutBuilder {
  static ClipLayout build(const std::vector<std::string>& names_of_rows, const std::vector<int>& frames) {
    if (names_of_rows.size() != frames.size()) throw OptionError("clip layout: one clip name per row needed");
    ClipLayout layout;
    for (std::size_t row = 0; row < names_of_rows.size(); ++row) {
      auto it = std::find(layout.clip_names.begin(), layout.clip_names.end(), names_of_rows[row]);
      if (it == layout.clip_names.end()) {
        layout.clip_names.push_back(names_of_rows[row]);
        layout.rows_of_clip.emplace_back();
        it = layout.clip_names.end() - 1;
      }
      const int clip = static_cast<int>(it - layout.clip_names.begin());
      layout.clip_of_row.push_back(clip);
      layout.frame_of_row.push_back(frames[row]);
      layout.rows_of_clip[static_cast<std::size_t>(clip)].push_back(static_cast<int>(row));
    }
    layout.position_in_clip_.assign(names_of_rows.size(), 0);
    for (auto& rows : layout.rows_of_clip) {
      // Playback order within a clip is frame order (failed frames leave gaps: they are skipped).
      std::stable_sort(rows.begin(), rows.end(), [&](int a, int b) {
        return layout.frame_of_row[static_cast<std::size_t>(a)] < layout.frame_of_row[static_cast<std::size_t>(b)];
      });
      for (std::size_t k = 0; k < rows.size(); ++k) layout.position_in_clip_[static_cast<std::size_t>(rows[k])] = static_cast<int>(k);
    }
    return layout;
  }
};

int ClipLayout::row_at_offset(int row, int offset) const {
  const auto& rows = rows_of_clip[static_cast<std::size_t>(clip_of_row[static_cast<std::size_t>(row)])];
  const long position = position_in_clip_[static_cast<std::size_t>(row)] + static_cast<long>(offset);
  if (position < 0 || position >= static_cast<long>(rows.size())) return -1;
  return rows[static_cast<std::size_t>(position)];
}

int ClipLayout::row_at_frame_offset(int row, int offset) const {
  const auto& rows = rows_of_clip[static_cast<std::size_t>(clip_of_row[static_cast<std::size_t>(row)])];
  const long wanted = static_cast<long>(frame_of_row[static_cast<std::size_t>(row)]) + offset;
  const auto it = std::lower_bound(rows.begin(), rows.end(), wanted, [&](int r, long frame) {
    return frame_of_row[static_cast<std::size_t>(r)] < frame;
  });
  if (it == rows.end() || frame_of_row[static_cast<std::size_t>(*it)] != wanted) return -1;
  return *it;
}

int ClipLayout::longest_clip_span() const {
  int span = 0;
  for (const auto& rows : rows_of_clip)
    if (!rows.empty())
      span = std::max(span, frame_of_row[static_cast<std::size_t>(rows.back())] -
                                frame_of_row[static_cast<std::size_t>(rows.front())]);
  return span;
}

int ClipLayout::next_row(int row) const { return row_at_offset(row, 1); }

ClipLayout ClipLayout::from_rows(const std::vector<std::string>& clip_names_of_rows,
                                 const std::vector<int>& frame_in_clip_of_rows) {
  return ClipLayoutBuilder::build(clip_names_of_rows, frame_in_clip_of_rows);
}

ClipLayout ClipLayout::single_clip(int rows, const std::string& name) {
  std::vector<int> frames(static_cast<std::size_t>(rows));
  std::iota(frames.begin(), frames.end(), 0);
  return from_rows(std::vector<std::string>(static_cast<std::size_t>(rows), name), frames);
}

}  // namespace seqsim
