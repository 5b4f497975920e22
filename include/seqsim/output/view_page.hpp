#pragma once
/// \file
/// The interactive page of a finished run (`seqsim view`, docs/viewer.md). The page is static:
/// index.html, its script and the run's data as script files (so that it opens from file://,
/// where browsers refuse fetch()), written into RUN_DIR/view/.

#include <cstddef>
#include <string>

namespace seqsim {

/// The most frames of a dense run the page shows: the browser holds its N x N matrices (256 MB
/// each at this size). Longer captures: a --neighbors run.
constexpr std::size_t view_max_dense_rows = 8192;

struct ViewOptions {
  /// The page's own files: a folder with index.html, viewer.js and viewer.css (viz/viewer).
  std::string assets_directory;
  /// three.js as Debian's libjs-three installs it: build/three.min.js (the classic build, which
  /// loads from file://) and examples/js/controls/OrbitControls.js.
  std::string three_directory = "/usr/share/javascript/three";
  /// Frames with more vertices are decimated (quadric error, one vertex subset for a sequence
  /// of one connectivity) to at most this many for the page; 0 = never.
  int max_vertices = 20000;
  bool show_progress = false;
};

struct ViewSummary {
  std::string index_html;  ///< the page
  std::size_t frames = 0;
  std::size_t vertices = 0;  ///< per frame on the page (of the first frame)
  bool shared_faces = false;
  bool decimated = false;
  std::size_t bytes = 0;  ///< of the data files written
};

/// Writes RUN_DIR/view/ (replacing an earlier one only once the new one is complete) from the
/// run's frames.csv, run.json, matrices or neighbour lists, eval.json and ground truth,
/// transitions.json and playlists (each optional but the run itself), and the frame files.
/// \throw InputError naming the file when the run or a frame cannot be read.
/// \throw Error when the page's files or three.js are missing, saying what to install.
ViewSummary write_view_page(const std::string& run_directory, const ViewOptions& options);

}  // namespace seqsim
