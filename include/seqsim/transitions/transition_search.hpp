#pragma once
/// \file
/// Candidate motion-graph transitions from a frame-to-frame distance matrix.
///
/// Kovar, Gleicher, Pighin, "Motion graphs", SIGGRAPH 2002, section 3 (windowed distances,
/// local minima below a threshold); on surfaces: Huang, Hilton, Starck, "Human motion synthesis
/// from 3D video", CVPR 2009 (surface motion graphs with shape-similarity matrices).

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "seqsim/transitions/clip_layout.hpp"

namespace seqsim {

struct TransitionParameters {
  /// Frame rate of the clips, to turn the times below into frames.
  double fps = 25.0;
  /// Half-window w: D_w compares 2w + 1 frames; about a third of a second in all (Kovar et al.
  /// compare windows of a few tenths of a second).
  double window_seconds = 1.0 / 3.0;
  /// Pairs of one clip closer than this are playback, not transitions.
  double min_gap_seconds = 1.0;
  /// Absolute threshold on D_w; 0 = relative (below).
  double threshold = 0.0;
  /// Relative threshold: this multiple of the median distance between consecutive frames,
  /// i.e. a transition may look at most this much worse than ordinary playback. Unlike a
  /// quantile it finds nothing when no frames are alike.
  double threshold_factor = 1.5;
  /// Minima closer than this many frames (in both indices) to a better one are dropped;
  /// 0 = the window length 2w + 1.
  int neighbourhood_frames = 0;
  /// Refinement: each windowed minimum (i, j) moves to the allowed pair (p, q) of smallest
  /// single-frame distance D(p, q) with p at most this many places from i in its clip's rows
  /// and q from j (frames that failed have no row and are skipped, as in the neighbourhood).
  /// The window compares motion; the refined pair is where the two clips look most alike frame
  /// by frame. 0 = off: the pairs are the windowed minima.
  int refine_frames = 0;

  /// Limits checked by validate(): a capture rate beyond any camera's, a window or gap beyond
  /// any motion's (they exist so that a typo cannot make the search run for hours).
  static constexpr double max_fps = 1000.0;
  static constexpr double max_seconds = 3600.0;
  /// (2 R + 1)^2 single-frame distances per transition: at R = 100, 40,401, a second of
  /// rotation-searched distances, where a neighbour-list run evaluates them on demand.
  static constexpr int max_refine_frames = 100;

  /// 2w + 1 rounded to frames: w = round(window_seconds * fps / 2), at least 0.
  int half_window() const;
  int min_gap_frames() const;
};

/// Checks every field against its range (fps in (0, max_fps], times in [0, max_seconds],
/// thresholds finite and not negative). \throw OptionError naming the command-line option.
void validate(const TransitionParameters& params);

/// A transition: from row `from` jump to row `to`; the frames around them look alike, and
/// playback continues with the frames after `to`. Cost is D_w(from, to), or with refinement D_w
/// of the windowed minimum it was refined from.
struct Transition {
  int from = 0;
  int to = 0;
  double cost = 0.0;
  int blend_frames = 0;  ///< frames to cross-fade over (the window length)
  /// With refinement (TransitionParameters::refine_frames > 0): the windowed minimum this pair
  /// was refined from (cost is D_w there, not at (from, to)), and D(from, to). Otherwise -1,
  /// -1 and NaN.
  int search_from = -1;
  int search_to = -1;
  double frame_cost = std::numeric_limits<double>::quiet_NaN();
};

/// D_w(i, j) = sum_k c_k D(i+k, j+k) / sum_k c_k over k = -w..w with triangular weights
/// c_k = w + 1 - |k|, using only offsets where both frames exist in their clips (windows are
/// clipped at clip ends and renormalised, so edges stay comparable). Offsets are in frames of
/// the clip (frame_in_clip), so a frame that failed is a missing term, like a clip end, and
/// never replaced by the frame after it. NaN marks a missing
/// distance: a NaN D(i, j) gives a NaN D_w(i, j), other NaN terms are left out like clip ends.
Eigen::MatrixXd time_filtered_distance(const Eigen::MatrixXd& distance, const ClipLayout& layout, int half_window);

/// Weighted sum of matrices each divided by its median off-diagonal value (NaN left out of the
/// median; a NaN entry stays NaN in the sum), so descriptors of different units combine
/// (`--transition-descriptor shvr:0.7,d2:0.3`).
/// \pre equal square sizes.
Eigen::MatrixXd combine_normalised(const std::vector<std::pair<Eigen::MatrixXd, double>>& weighted);

/// The median of the known entries of \p playback (TransitionSearchResult::playback, D_w(i,
/// next(i)) by row): what one frame of ordinary playback costs; 0 when none is known.
double median_playback_cost(const std::vector<double>& playback);

struct TransitionSearchResult {
  Eigen::MatrixXd filtered;              ///< D_w (empty from find_transitions_among)
  /// D_w(i, next(i)) of each row i, what playing on costs (NaN at a clip's last row, or where a
  /// distance is missing); made by both searches, for the cheapest paths through the graph.
  std::vector<double> playback;
  std::vector<Transition> transitions;  ///< both directions of each pair, sorted by cost then rows
  double threshold = 0.0;               ///< the threshold used (absolute)
  int half_window = 0;
  int min_gap_frames = 0;
  std::size_t missing_pairs = 0;  ///< pairs i < j whose distance is NaN: never transitions
};

/// Local minima of D_w below the threshold, outside each clip's playback band, with
/// non-minimum suppression within the neighbourhood, each refined to the best single-frame pair
/// near it when params.refine_frames > 0 (never a pair of larger D than the minimum itself; two
/// minima refined to one pair give it once). Deterministic.
TransitionSearchResult find_transitions(const Eigen::MatrixXd& distance, const ClipLayout& layout,
                                        const TransitionParameters& params);

/// The distance D(i, j) of two matrix rows, evaluated on demand (NaN: not measurable).
using PairDistance = std::function<double(int, int)>;

/// find_transitions without the matrix, for a run with neighbour lists: the same D_w,
/// threshold, playback band, minimum test and suppression, with D evaluated on demand through
/// \p distance (each pair once), for the candidate pairs \p candidates only (e.g. each frame's
/// nearest frames outside its playback band). A pair that is a transition of the dense search
/// and a candidate here is found here; one that is not a candidate is not, so the result is the
/// dense one restricted to the candidates, except that a dense transition outside them no longer
/// suppresses its neighbours. With params.refine_frames > 0 the refinement evaluates D also at
/// pairs that are not candidates (up to (2 R + 1)^2 per transition). result.filtered stays
/// empty (result.playback is filled); missing_pairs counts the pairs of
/// rows of which one is not measurable (D(i, i) NaN).
TransitionSearchResult find_transitions_among(const std::vector<std::pair<int, int>>& candidates,
                                              const PairDistance& distance, const ClipLayout& layout,
                                              const TransitionParameters& params);

}  // namespace seqsim
