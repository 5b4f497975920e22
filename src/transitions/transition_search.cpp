#include "seqsim/transitions/transition_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <tuple>
#include <unordered_map>

#include "seqsim/core/error.hpp"

namespace seqsim {

namespace {

void require_range(double value, double low, double high, bool low_open, const char* option, const char* unit) {
  const bool above_low = low_open ? value > low : value >= low;
  if (!(std::isfinite(value) && above_low && value <= high)) {
    std::ostringstream message;
    message << option << " must be in " << (low_open ? "(" : "[") << low << ", " << high << "] " << unit << ", not "
            << value;
    throw OptionError(message.str());
  }
}

/// Whether rows a and b may be joined: not the same row, not within one clip's playback band.
bool allowed_pair(const ClipLayout& layout, int min_gap_frames, int a, int b) {
  if (a == b) return false;
  if (layout.clip_of_row[static_cast<std::size_t>(a)] != layout.clip_of_row[static_cast<std::size_t>(b)]) return true;
  return std::abs(layout.frame_of_row[static_cast<std::size_t>(a)] - layout.frame_of_row[static_cast<std::size_t>(b)]) >=
         min_gap_frames;
}

/// The allowed pair (p, q), p within \p reach rows of i in its clip and q of j, of smallest
/// D(p, q) (NaN left out); ties go to the pair nearer (i, j), then to the smaller rows. (i, j)
/// itself is among them, so the result is never worse than it in D.
std::pair<int, int> best_frame_pair(int i, int j, int reach, const ClipLayout& layout, int min_gap_frames,
                                    const PairDistance& distance) {
  std::tuple<double, int, int, int> best{distance(i, j), 0, i, j};
  if (std::isnan(std::get<0>(best))) std::get<0>(best) = std::numeric_limits<double>::infinity();
  for (int a = -reach; a <= reach; ++a) {
    const int p = layout.row_at_offset(i, a);
    if (p < 0) continue;
    for (int b = -reach; b <= reach; ++b) {
      const int q = layout.row_at_offset(j, b);
      if (q < 0 || !allowed_pair(layout, min_gap_frames, p, q)) continue;
      const double value = distance(p, q);
      if (std::isnan(value)) continue;
      best = std::min(best, std::tuple<double, int, int, int>{value, std::abs(a) + std::abs(b), p, q});
    }
  }
  return {std::get<2>(best), std::get<3>(best)};
}

/// Sorts the local minima (cost, i, j) and keeps the first of each neighbourhood of \p radius
/// frames (plateaus give several equal minima side by side), both directions of each; with
/// params.refine_frames > 0 each kept minimum is refined to its best single-frame pair by
/// \p distance (D, not D_w).
void keep_separated_minima(std::vector<std::tuple<double, int, int>>& candidates, const ClipLayout& layout,
                           long radius, const TransitionParameters& params, const PairDistance& distance,
                           TransitionSearchResult& result) {
  std::sort(candidates.begin(), candidates.end());
  // Plateaus give several equal minima side by side: keep the first of each neighbourhood.
  std::vector<std::pair<int, int>> accepted;
  auto near = [&](int a, int b) {
    return layout.clip_of_row[static_cast<std::size_t>(a)] == layout.clip_of_row[static_cast<std::size_t>(b)] &&
           std::abs(layout.frame_of_row[static_cast<std::size_t>(a)] - layout.frame_of_row[static_cast<std::size_t>(b)]) <= radius;
  };
  for (const auto& [cost, i, j] : candidates) {
    const bool suppressed = std::any_of(accepted.begin(), accepted.end(),
                                        [&](const auto& kept) { return near(kept.first, i) && near(kept.second, j); });
    if (suppressed) continue;
    accepted.emplace_back(i, j);
    const int blend = 2 * result.half_window + 1;
    if (params.refine_frames <= 0) {
      result.transitions.push_back({i, j, cost, blend});
      result.transitions.push_back({j, i, cost, blend});
      continue;
    }
    const auto [p, q] = best_frame_pair(i, j, params.refine_frames, layout, result.min_gap_frames, distance);
    const bool repeated = std::any_of(result.transitions.begin(), result.transitions.end(),
                                      [&, p = p, q = q](const Transition& t) { return t.from == p && t.to == q; });
    if (repeated) continue;  // a better minimum nearby refined to the same pair
    const double frame_cost = distance(p, q);
    result.transitions.push_back({p, q, cost, blend, i, j, frame_cost});
    result.transitions.push_back({q, p, cost, blend, j, i, frame_cost});
  }
  std::stable_sort(result.transitions.begin(), result.transitions.end(), [](const Transition& a, const Transition& b) {
    return std::tie(a.cost, a.from, a.to) < std::tie(b.cost, b.from, b.to);
  });
}

}  // namespace

void validate(const TransitionParameters& p) {
  require_range(p.fps, 0.0, TransitionParameters::max_fps, true, "--fps", "frames per second");
  require_range(p.window_seconds, 0.0, TransitionParameters::max_seconds, false, "--window", "seconds");
  require_range(p.min_gap_seconds, 0.0, TransitionParameters::max_seconds, false, "--min-gap", "seconds");
  require_range(p.threshold, 0.0, std::numeric_limits<double>::max(), false, "--transition-threshold", "");
  require_range(p.threshold_factor, 0.0, 1e6, true, "--transition-factor", "");
  if (p.neighbourhood_frames < 0) throw OptionError("the transition neighbourhood must be 0 or more frames");
  if (p.refine_frames < 0 || p.refine_frames > TransitionParameters::max_refine_frames)
    throw OptionError("--refine-frames must be in [0, " + std::to_string(TransitionParameters::max_refine_frames) +
                      "] frames, not " + std::to_string(p.refine_frames));
}

int TransitionParameters::half_window() const {
  return std::max(0, static_cast<int>(std::lround(std::min(window_seconds * fps / 2.0, 1e9))));
}

int TransitionParameters::min_gap_frames() const {
  return std::max(1, static_cast<int>(std::lround(std::min(min_gap_seconds * fps, 1e9))));
}

Eigen::MatrixXd time_filtered_distance(const Eigen::MatrixXd& distance, const ClipLayout& layout, int half_window) {
  const int n = layout.rows();
  if (distance.rows() != n || distance.cols() != n)
    throw OptionError("time filter: the matrix is " + std::to_string(distance.rows()) + " x " +
                      std::to_string(distance.cols()) + " but the layout has " + std::to_string(n) + " rows");
  if (half_window == 0) return distance;
  // Time offsets beyond the longest clip leave every clip: a window longer than the run only
  // weighs what exists.
  const int reach = std::min(half_window, layout.longest_clip_span());
  // The frame k frames (in time) from each row, computed once: -1 where the clip ends or the
  // frame failed, so the window compares frames the same time apart and leaves out missing ones.
  Eigen::MatrixXi offset_rows(n, 2 * reach + 1);
  for (int i = 0; i < n; ++i)
    for (int k = -reach; k <= reach; ++k) offset_rows(i, k + reach) = layout.row_at_frame_offset(i, k);
  Eigen::MatrixXd filtered(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      double sum = 0.0, weight = 0.0;
      if (std::isnan(distance(i, j))) {
        filtered(i, j) = distance(i, j);  // the pair itself is unknown (a descriptor failed on a frame)
        continue;
      }
      for (int k = -reach; k <= reach; ++k) {
        const int a = offset_rows(i, k + reach), b = offset_rows(j, k + reach);
        if (a < 0 || b < 0 || std::isnan(distance(a, b))) continue;  // missing neighbours weigh nothing
        const double c = half_window + 1 - std::abs(k);
        sum += c * distance(a, b);
        weight += c;
      }
      filtered(i, j) = sum / weight;  // k = 0 always exists
    }
  return filtered;
}

Eigen::MatrixXd combine_normalised(const std::vector<std::pair<Eigen::MatrixXd, double>>& weighted) {
  if (weighted.empty()) throw OptionError("no matrices to combine");
  const Eigen::Index n = weighted.front().first.rows();
  Eigen::MatrixXd combined = Eigen::MatrixXd::Zero(n, n);
  for (const auto& [matrix, weight] : weighted) {
    if (matrix.rows() != n || matrix.cols() != n) throw OptionError("matrices to combine differ in size");
    std::vector<double> off_diagonal;
    off_diagonal.reserve(static_cast<std::size_t>(n * (n - 1) / 2));
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = i + 1; j < n; ++j)
        if (!std::isnan(matrix(i, j))) off_diagonal.push_back(matrix(i, j));
    double median = 1.0;
    if (!off_diagonal.empty()) {
      auto middle = off_diagonal.begin() + static_cast<std::ptrdiff_t>(off_diagonal.size() / 2);
      std::nth_element(off_diagonal.begin(), middle, off_diagonal.end());
      if (*middle > 0.0) median = *middle;
    }
    combined += (weight / median) * matrix;
  }
  return combined;
}

double median_playback_cost(const std::vector<double>& playback) {
  std::vector<double> steps;
  for (const double step : playback)
    if (!std::isnan(step)) steps.push_back(step);
  if (steps.empty()) return 0.0;
  auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  return *middle;
}

TransitionSearchResult find_transitions(const Eigen::MatrixXd& distance, const ClipLayout& layout,
                                        const TransitionParameters& params) {
  validate(params);
  TransitionSearchResult result;
  result.half_window = params.half_window();
  result.min_gap_frames = params.min_gap_frames();
  result.filtered = time_filtered_distance(distance, layout, result.half_window);
  const Eigen::MatrixXd& filtered = result.filtered;
  const int n = layout.rows();
  result.playback.assign(static_cast<std::size_t>(n), std::numeric_limits<double>::quiet_NaN());
  for (int i = 0; i < n; ++i)
    if (layout.next_row(i) >= 0) result.playback[static_cast<std::size_t>(i)] = filtered(i, layout.next_row(i));
  result.threshold = params.threshold > 0.0 ? params.threshold : params.threshold_factor * median_playback_cost(result.playback);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) result.missing_pairs += std::isnan(filtered(i, j)) ? 1 : 0;
  const long radius = params.neighbourhood_frames > 0 ? params.neighbourhood_frames : 2L * result.half_window + 1;
  // Offsets (positions in a clip) beyond n rows reach no row: the search loops need go no further.
  const int search_radius = static_cast<int>(std::min<long>(radius, n));
  auto allowed = [&](int a, int b) { return allowed_pair(layout, result.min_gap_frames, a, b); };
  // Candidates: allowed pairs i < j below the threshold that no allowed neighbour undercuts.
  std::vector<std::tuple<double, int, int>> candidates;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double cost = filtered(i, j);
      if (!(cost < result.threshold) || !allowed(i, j)) continue;
      bool minimum = true;
      for (int a = -search_radius; a <= search_radius && minimum; ++a) {
        const int p = layout.row_at_offset(i, a);
        if (p < 0) continue;
        for (int b = -search_radius; b <= search_radius; ++b) {
          const int q = layout.row_at_offset(j, b);
          if (q < 0 || !allowed(p, q)) continue;
          if (filtered(p, q) < cost) {
            minimum = false;
            break;
          }
        }
      }
      if (minimum) candidates.emplace_back(cost, i, j);
    }
  keep_separated_minima(candidates, layout, radius, params,
                        [&distance](int a, int b) { return distance(a, b); }, result);
  return result;
}

TransitionSearchResult find_transitions_among(const std::vector<std::pair<int, int>>& candidate_pairs,
                                              const PairDistance& distance, const ClipLayout& layout,
                                              const TransitionParameters& params) {
  validate(params);
  TransitionSearchResult result;
  result.half_window = params.half_window();
  result.min_gap_frames = params.min_gap_frames();
  const int n = layout.rows();
  const int w = result.half_window;
  const int reach = std::min(w, layout.longest_clip_span());
  const auto key = [n](int a, int b) {
    if (a > b) std::swap(a, b);
    return static_cast<std::uint64_t>(a) * static_cast<std::uint64_t>(n) + static_cast<std::uint64_t>(b);
  };
  std::unordered_map<std::uint64_t, double> d_memo, dw_memo;
  const auto d = [&](int a, int b) {
    const auto [it, fresh] = d_memo.try_emplace(key(a, b), 0.0);
    if (fresh) it->second = distance(std::min(a, b), std::max(a, b));
    return it->second;
  };
  // D_w(i, j) exactly as time_filtered_distance computes it.
  const auto dw = [&](int i, int j) {
    const auto [it, fresh] = dw_memo.try_emplace(key(i, j), 0.0);
    if (!fresh) return it->second;
    if (std::isnan(d(i, j))) return it->second = std::numeric_limits<double>::quiet_NaN();
    if (w == 0) return it->second = d(i, j);
    double sum = 0.0, weight = 0.0;
    for (int k = -reach; k <= reach; ++k) {
      const int a = layout.row_at_frame_offset(i, k), b = layout.row_at_frame_offset(j, k);
      if (a < 0 || b < 0) continue;
      const double value = d(a, b);
      if (std::isnan(value)) continue;
      const double c = w + 1 - std::abs(k);
      sum += c * value;
      weight += c;
    }
    return it->second = sum / weight;
  };
  // Rows the descriptor could not describe, and the pairs they leave out.
  std::vector<bool> measurable(static_cast<std::size_t>(n));
  std::size_t unmeasurable = 0;
  for (int i = 0; i < n; ++i) {
    measurable[static_cast<std::size_t>(i)] = !std::isnan(distance(i, i));
    unmeasurable += measurable[static_cast<std::size_t>(i)] ? 0 : 1;
  }
  result.missing_pairs = unmeasurable * (static_cast<std::size_t>(n) - unmeasurable) + unmeasurable * (unmeasurable - 1) / 2;
  // What playing on costs, row by row: the playback edges' costs and the relative threshold.
  result.playback.assign(static_cast<std::size_t>(n), std::numeric_limits<double>::quiet_NaN());
  for (int i = 0; i < n; ++i) {
    const int next = layout.next_row(i);
    if (next >= 0 && measurable[static_cast<std::size_t>(i)] && measurable[static_cast<std::size_t>(next)])
      result.playback[static_cast<std::size_t>(i)] = dw(i, next);
  }
  result.threshold = params.threshold > 0.0 ? params.threshold : params.threshold_factor * median_playback_cost(result.playback);
  const long radius = params.neighbourhood_frames > 0 ? params.neighbourhood_frames : 2L * w + 1;
  const int search_radius = static_cast<int>(std::min<long>(radius, n));
  const auto allowed = [&](int a, int b) { return allowed_pair(layout, result.min_gap_frames, a, b); };
  // Whether no allowed pair within `within` offsets undercuts (i, j).
  const auto minimum_within = [&](int i, int j, double cost, int within) {
    for (int a = -within; a <= within; ++a) {
      const int p = layout.row_at_offset(i, a);
      if (p < 0) continue;
      for (int b = -within; b <= within; ++b) {
        const int q = layout.row_at_offset(j, b);
        if (q < 0 || !allowed(p, q)) continue;
        if (dw(p, q) < cost) return false;
      }
    }
    return true;
  };
  std::vector<std::pair<int, int>> pairs;
  for (auto [i, j] : candidate_pairs) {
    if (i > j) std::swap(i, j);
    if (i >= 0 && j < n && allowed(i, j)) pairs.emplace_back(i, j);
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  std::vector<std::tuple<double, int, int>> minima;
  for (const auto& [i, j] : pairs) {
    const double cost = dw(i, j);
    if (!(cost < result.threshold)) continue;
    // The adjacent pairs first: most candidates that are not minima fail there, cheaply.
    if (!minimum_within(i, j, cost, std::min(1, search_radius)) || !minimum_within(i, j, cost, search_radius)) continue;
    minima.emplace_back(cost, i, j);
  }
  keep_separated_minima(minima, layout, radius, params, d, result);
  return result;
}

}  // namespace seqsim
