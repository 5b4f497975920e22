#include <catch2/catch.hpp>
#include <cmath>
#include <set>
#include <tuple>

#include "seqsim/core/error.hpp"
#include "seqsim/transitions/transition_search.hpp"

using namespace seqsim;

namespace {

/// Distances between frames that show the "poses" given: |pose_a - pose_b|.
Eigen::MatrixXd pose_distances(const std::vector<double>& poses) {
  const auto n = static_cast<Eigen::Index>(poses.size());
  Eigen::MatrixXd d(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) d(i, j) = std::abs(poses[static_cast<std::size_t>(i)] - poses[static_cast<std::size_t>(j)]);
  return d;
}

/// Every ordered pair of n rows, as candidates of find_transitions_among.
std::vector<std::pair<int, int>> every_pair(int n) {
  std::vector<std::pair<int, int>> all;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) all.emplace_back(i, j);
  return all;
}

}  // namespace

TEST_CASE("time filtering averages aligned windows and clips them at clip ends") {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(6, 6);
  d(2, 4) = d(4, 2) = 6.0;
  const ClipLayout one = ClipLayout::single_clip(6);
  const Eigen::MatrixXd f = time_filtered_distance(d, one, 1);
  // Weights 1, 2, 1: D_w(2, 4) = 2 * 6 / 4, and the pair (1, 3) sees D(2, 4) with weight 1.
  CHECK(f(2, 4) == Approx(3.0));
  CHECK(f(1, 3) == Approx(1.5));
  CHECK(f(3, 5) == Approx(6.0 / 3.0));  // offset +1 leaves the clip: weights 1 and 2 remain
  CHECK(f(0, 0) == 0.0);
  CHECK(f == f.transpose());
}

TEST_CASE("a cycle played twice gives transitions exactly one period apart") {
  std::vector<double> poses;
  for (int k = 0; k < 90; ++k) poses.push_back(k % 30);
  TransitionParameters params;  // 25 fps: half window 4, minimum gap 25 frames
  const auto found = find_transitions(pose_distances(poses), ClipLayout::single_clip(90), params);
  REQUIRE_FALSE(found.transitions.empty());
  CHECK(found.half_window == 4);
  CHECK(found.min_gap_frames == 25);
  for (const Transition& t : found.transitions) {
    INFO(t.from << " -> " << t.to);
    CHECK(std::abs(t.from - t.to) % 30 == 0);
    CHECK(t.cost == Approx(0.0).margin(1e-12));
    CHECK(t.blend_frames == 9);
  }
}

TEST_CASE("clip B = clip A shifted by 20 frames: transitions exactly at the matching frames") {
  std::vector<double> poses;
  std::vector<std::string> clips;
  std::vector<int> frames;
  for (int k = 0; k < 50; ++k) poses.push_back(k), clips.push_back("A"), frames.push_back(k);
  for (int k = 0; k < 50; ++k) poses.push_back(k + 20), clips.push_back("B"), frames.push_back(k);
  const ClipLayout layout = ClipLayout::from_rows(clips, frames);
  const auto found = find_transitions(pose_distances(poses), layout, TransitionParameters{});
  REQUIRE_FALSE(found.transitions.empty());
  for (const Transition& t : found.transitions) {
    const int a = t.from < 50 ? t.from : t.to, b = t.from < 50 ? t.to : t.from;
    REQUIRE(layout.clip_of_row[static_cast<std::size_t>(a)] != layout.clip_of_row[static_cast<std::size_t>(b)]);
    CHECK(layout.frame_of_row[static_cast<std::size_t>(a)] - layout.frame_of_row[static_cast<std::size_t>(b)] == 20);
  }
}

TEST_CASE("no transitions when the clips share no similar frames, and the threshold is respected") {
  std::vector<double> poses;
  std::vector<std::string> clips;
  std::vector<int> frames;
  for (int k = 0; k < 40; ++k) poses.push_back(k), clips.push_back("A"), frames.push_back(k);
  for (int k = 0; k < 40; ++k) poses.push_back(100 + k), clips.push_back("B"), frames.push_back(k);
  const ClipLayout layout = ClipLayout::from_rows(clips, frames);
  const Eigen::MatrixXd d = pose_distances(poses);
  const auto none = find_transitions(d, layout, TransitionParameters{});
  CHECK(none.transitions.empty());
  CHECK(none.threshold == Approx(1.5));  // 1.5 x the consecutive-frame distance of 1
  TransitionParameters loose;
  loose.threshold = 70.0;  // absolute: now the closest cross-clip windows qualify
  const auto some = find_transitions(d, layout, loose);
  REQUIRE_FALSE(some.transitions.empty());
  for (const Transition& t : some.transitions) CHECK(t.cost < 70.0);
}

TEST_CASE("normalised combination weights matrices of different units alike") {
  Eigen::MatrixXd a(3, 3), b(3, 3);
  a << 0, 1, 2, 1, 0, 3, 2, 3, 0;
  b = 100.0 * a;
  const Eigen::MatrixXd c = combine_normalised({{a, 0.5}, {b, 0.5}});
  CHECK(c.isApprox(a / 2.0));  // both medians are 2 and 200
}

TEST_CASE("transition parameters are checked against their ranges") {
  CHECK_NOTHROW(validate(TransitionParameters{}));
  const auto refused = [](auto change) {
    TransitionParameters p;
    change(p);
    return [p] { validate(p); };
  };
  CHECK_THROWS_AS(refused([](auto& p) { p.fps = 0; })(), OptionError);
  CHECK_THROWS_AS(refused([](auto& p) { p.fps = std::nan(""); })(), OptionError);
  CHECK_THROWS_AS(refused([](auto& p) { p.fps = 1e9; })(), OptionError);
  CHECK_THROWS_AS(refused([](auto& p) { p.window_seconds = 1e7; })(), OptionError);
  CHECK_THROWS_AS(refused([](auto& p) { p.window_seconds = -1; })(), OptionError);
  CHECK_THROWS_AS(refused([](auto& p) { p.min_gap_seconds = INFINITY; })(), OptionError);
  CHECK_THROWS_AS(refused([](auto& p) { p.threshold = -1; })(), OptionError);
  CHECK_THROWS_AS(refused([](auto& p) { p.threshold_factor = 0; })(), OptionError);
  CHECK_THROWS_AS(refused([](auto& p) { p.neighbourhood_frames = -1; })(), OptionError);
  CHECK_THROWS_AS(refused([](auto& p) { p.refine_frames = -1; })(), OptionError);
  CHECK_THROWS_AS(refused([](auto& p) { p.refine_frames = TransitionParameters::max_refine_frames + 1; })(), OptionError);
}

TEST_CASE("a window or neighbourhood longer than the run gives the result of one as long as the run") {
  std::vector<double> poses;
  for (int k = 0; k < 30; ++k) poses.push_back(std::sin(0.5 * k));
  const Eigen::MatrixXd d = pose_distances(poses);
  const ClipLayout one = ClipLayout::single_clip(30);
  // Offsets beyond the run reach no frame, so the filter weighs only what exists, with the
  // triangular weights of the half-window given.
  const int w = 1'000'000;
  const Eigen::MatrixXd huge = time_filtered_distance(d, one, w);
  for (int i : {0, 7, 29})
    for (int j : {0, 13, 29}) {
      double sum = 0.0, weight = 0.0;
      for (int k = -29; k <= 29; ++k)
        if (i + k >= 0 && i + k < 30 && j + k >= 0 && j + k < 30) {
          sum += (w + 1.0 - std::abs(k)) * d(i + k, j + k);
          weight += w + 1.0 - std::abs(k);
        }
      CHECK(huge(i, j) == Approx(sum / weight).epsilon(1e-12));
    }
  TransitionParameters wide;
  wide.fps = 1000;
  wide.window_seconds = 0.002;
  wide.threshold_factor = 1e5;
  wide.neighbourhood_frames = 1'000'000'000;
  TransitionParameters run_long = wide;
  run_long.neighbourhood_frames = 30;
  const auto a = find_transitions(d, one, wide), b = find_transitions(d, one, run_long);
  REQUIRE(a.transitions.size() == b.transitions.size());
  for (std::size_t k = 0; k < a.transitions.size(); ++k) {
    CHECK(a.transitions[k].from == b.transitions[k].from);
    CHECK(a.transitions[k].to == b.transitions[k].to);
  }
}

TEST_CASE("the time filter compares frames the same time apart and leaves failed frames out") {
  // One clip whose frame 2 failed: rows 0..3 are frames 0, 1, 3, 4.
  const ClipLayout gap = ClipLayout::from_rows({"c", "c", "c", "c"}, {0, 1, 3, 4});
  CHECK(gap.row_at_frame_offset(1, 1) == -1);  // frame 2 is missing
  CHECK(gap.row_at_frame_offset(1, 2) == 2);   // frame 3
  CHECK(gap.row_at_offset(1, 1) == 2);         // playback steps over the gap
  CHECK(gap.longest_clip_span() == 4);
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(4, 4);
  d(2, 3) = d(3, 2) = 4.0;  // frames 3 and 4
  // D_1(row 1, row 2) = frames (1, 3): offsets -1 -> (0, 2) missing, +1 -> (2, 4) missing; only
  // k = 0 remains: D(1, 2) = 0. Stepping by rows would have used (row 2, row 3) = 4 at k = +1.
  const Eigen::MatrixXd f = time_filtered_distance(d, gap, 1);
  CHECK(f(1, 2) == 0.0);
  // D_1(row 2, row 3) = frames (3, 4): k = -1 -> (2, 3) missing, k = +1 -> (4, 5) outside.
  CHECK(f(2, 3) == 4.0);
  // Without the gap the same rows step by one frame everywhere.
  const ClipLayout dense = ClipLayout::single_clip(4);
  CHECK(time_filtered_distance(d, dense, 1)(1, 2) == Approx(4.0 / 4.0));
}

namespace {

/// Both searches' transitions as (from, to, cost) triples.
std::vector<std::tuple<int, int, double>> triples(const TransitionSearchResult& r) {
  std::vector<std::tuple<int, int, double>> out;
  for (const Transition& t : r.transitions) out.emplace_back(t.from, t.to, t.cost);
  return out;
}

}  // namespace

TEST_CASE("the transition search among candidate pairs equals the dense search when every pair is a candidate") {
  // Two clips of a noisy periodic motion, a failed frame in the second (a missing time step),
  // and a row the descriptor could not describe (NaN).
  std::vector<double> poses;
  std::vector<std::string> clips;
  std::vector<int> frames;
  for (int k = 0; k < 70; ++k) poses.push_back(std::sin(k * 0.21) + 0.03 * std::cos(k * 1.7)), clips.push_back("A"), frames.push_back(k);
  for (int k = 0; k < 60; ++k)
    if (k != 17) poses.push_back(std::sin(k * 0.19 + 1.0) + 0.02 * std::sin(k * 2.3)), clips.push_back("B"), frames.push_back(k);
  Eigen::MatrixXd d = pose_distances(poses);
  const int n = static_cast<int>(poses.size());
  d.row(40).setConstant(std::nan(""));
  d.col(40).setConstant(std::nan(""));
  const ClipLayout layout = ClipLayout::from_rows(clips, frames);
  const std::vector<std::pair<int, int>> all = every_pair(n);
  long calls = 0;
  const PairDistance on_demand = [&](int i, int j) {
    ++calls;
    return d(i, j);
  };
  for (const double factor : {1.5, 3.0}) {
    INFO("threshold factor " << factor);
    TransitionParameters params;
    params.threshold_factor = factor;
    const TransitionSearchResult dense = find_transitions(d, layout, params);
    calls = 0;
    const TransitionSearchResult sparse = find_transitions_among(all, on_demand, layout, params);
    REQUIRE_FALSE(dense.transitions.empty());
    CHECK(triples(sparse) == triples(dense));
    CHECK(sparse.threshold == dense.threshold);
    CHECK(sparse.missing_pairs == dense.missing_pairs);
    CHECK(sparse.filtered.size() == 0);
    CHECK(calls <= static_cast<long>(n) * (n + 1) / 2 + n);  // each pair at most once, and the diagonal
  }
  // Only the dense transitions themselves as candidates: still found, with fewer distances.
  TransitionParameters params;
  const TransitionSearchResult dense = find_transitions(d, layout, params);
  std::vector<std::pair<int, int>> found;
  for (const Transition& t : dense.transitions) found.emplace_back(t.from, t.to);
  calls = 0;
  CHECK(triples(find_transitions_among(found, on_demand, layout, params)) == triples(dense));
  CHECK(calls < static_cast<long>(n) * (n + 1) / 2);  // fewer than every pair
  // No candidates, no transitions.
  CHECK(find_transitions_among({}, on_demand, layout, params).transitions.empty());
}

TEST_CASE("refinement moves a windowed minimum to the best single-frame pair near it") {
  // Clip B replays clip A 20 frames on (B's k as A's k + 20, off by 0.01 + 0.002 |k - 25|, so
  // the best window is near B's 25), except that B's frame 22 is an exact copy of A's frame 49:
  // one matching frame whose window (the motion around it) does not match, so the windowed
  // minimum stays near the shifted diagonal and only the refinement finds the copy.
  std::vector<double> poses;
  std::vector<std::string> clips;
  std::vector<int> frames;
  for (int k = 0; k < 60; ++k) poses.push_back(0.1 * k), clips.push_back("A"), frames.push_back(k);
  for (int k = 0; k < 40; ++k)
    poses.push_back(0.1 * (k + 20) + 0.01 + 0.002 * std::abs(k - 25)), clips.push_back("B"), frames.push_back(k);
  const ClipLayout layout = ClipLayout::from_rows(clips, frames);
  const int copy = 60 + 22;
  poses[static_cast<std::size_t>(copy)] = poses[49];
  const Eigen::MatrixXd d = pose_distances(poses);
  TransitionParameters params;  // half window 4, neighbourhood 9
  const TransitionSearchResult plain = find_transitions(d, layout, params);
  REQUIRE_FALSE(plain.transitions.empty());
  bool copy_found = false;
  for (const Transition& t : plain.transitions) {
    CHECK(t.search_from == -1);
    CHECK(std::isnan(t.frame_cost));
    copy_found = copy_found || (t.from == 49 && t.to == copy);
  }
  CHECK_FALSE(copy_found);
  params.refine_frames = 12;
  const TransitionSearchResult refined = find_transitions(d, layout, params);
  REQUIRE_FALSE(refined.transitions.empty());
  for (const Transition& t : refined.transitions) {
    INFO(t.search_from << " -> " << t.search_to << " refined to " << t.from << " -> " << t.to);
    // The smallest D over the allowed pairs within reach, by frames of the two clips.
    double smallest = INFINITY;
    for (int p = 0; p < layout.rows(); ++p)
      for (int q = 0; q < layout.rows(); ++q) {
        const bool near = layout.clip_of_row[p] == layout.clip_of_row[t.search_from] &&
                          layout.clip_of_row[q] == layout.clip_of_row[t.search_to] &&
                          std::abs(layout.frame_of_row[p] - layout.frame_of_row[t.search_from]) <= 12 &&
                          std::abs(layout.frame_of_row[q] - layout.frame_of_row[t.search_to]) <= 12;
        const bool allowed = layout.clip_of_row[p] != layout.clip_of_row[q] ||
                             std::abs(layout.frame_of_row[p] - layout.frame_of_row[q]) >= refined.min_gap_frames;
        if (near && allowed) smallest = std::min(smallest, d(p, q));
      }
    CHECK(t.frame_cost == d(t.from, t.to));
    CHECK(t.frame_cost == smallest);
    CHECK(t.cost == refined.filtered(t.search_from, t.search_to));
    copy_found = copy_found || (t.from == 49 && t.to == copy);
  }
  CHECK(copy_found);
  // The copy lies 5 frames from the minimum in B: out of reach at 4.
  params.refine_frames = 4;
  for (const Transition& t : find_transitions(d, layout, params).transitions) CHECK(t.to != copy);
}

TEST_CASE("refined transitions are never worse in D than the windowed minima, dense or among candidates") {
  std::vector<double> poses;
  std::vector<std::string> clips;
  std::vector<int> frames;
  for (int k = 0; k < 80; ++k)
    poses.push_back(std::sin(k * 0.23) + 0.05 * std::cos(k * 2.9)), clips.push_back("A"), frames.push_back(k);
  for (int k = 0; k < 50; ++k)
    poses.push_back(std::sin(k * 0.2 + 0.7) + 0.04 * std::sin(k * 3.1)), clips.push_back("B"), frames.push_back(k);
  Eigen::MatrixXd d = pose_distances(poses);
  const int n = static_cast<int>(poses.size());
  d.row(30).setConstant(std::nan(""));
  d.col(30).setConstant(std::nan(""));
  const ClipLayout layout = ClipLayout::from_rows(clips, frames);
  const std::vector<std::pair<int, int>> all = every_pair(n);
  const PairDistance on_demand = [&](int i, int j) { return d(i, j); };
  for (const int reach : {1, 4, 12}) {
    INFO("refine " << reach);
    TransitionParameters params;
    params.threshold_factor = 3.0;
    const TransitionSearchResult plain = find_transitions(d, layout, params);
    params.refine_frames = reach;
    const TransitionSearchResult refined = find_transitions(d, layout, params);
    REQUIRE_FALSE(refined.transitions.empty());
    int moved = 0;
    for (const Transition& t : refined.transitions) {
      CHECK(t.frame_cost <= d(t.search_from, t.search_to));
      CHECK(std::abs(layout.frame_of_row[t.from] - layout.frame_of_row[t.search_from]) <= reach);
      CHECK(std::abs(layout.frame_of_row[t.to] - layout.frame_of_row[t.search_to]) <= reach);
      CHECK_FALSE(std::isnan(t.frame_cost));
      if (layout.clip_of_row[t.from] == layout.clip_of_row[t.to])
        CHECK(std::abs(layout.frame_of_row[t.from] - layout.frame_of_row[t.to]) >= refined.min_gap_frames);
      moved += (t.from != t.search_from || t.to != t.search_to) ? 1 : 0;
      // The windowed minimum it came from is one of the unrefined search's transitions.
      CHECK(std::any_of(plain.transitions.begin(), plain.transitions.end(), [&](const Transition& p) {
        return p.from == t.search_from && p.to == t.search_to && p.cost == t.cost;
      }));
    }
    CHECK(moved > 0);  // the noise puts single-frame minima off the windowed ones
    // Each pair once: minima that refine to one pair give it once.
    std::set<std::pair<int, int>> distinct;
    for (const Transition& t : refined.transitions) distinct.emplace(t.from, t.to);
    CHECK(distinct.size() == refined.transitions.size());
    INFO("plain " << plain.transitions.size() << " refined " << refined.transitions.size());
    CHECK(refined.transitions.size() <= plain.transitions.size());
    // Among all pairs as candidates: the same refined pairs.
    const TransitionSearchResult sparse = find_transitions_among(all, on_demand, layout, params);
    REQUIRE(sparse.transitions.size() == refined.transitions.size());
    for (std::size_t k = 0; k < sparse.transitions.size(); ++k) {
      CHECK(sparse.transitions[k].from == refined.transitions[k].from);
      CHECK(sparse.transitions[k].to == refined.transitions[k].to);
      CHECK(sparse.transitions[k].search_from == refined.transitions[k].search_from);
      CHECK(sparse.transitions[k].frame_cost == refined.transitions[k].frame_cost);
    }
  }
}
