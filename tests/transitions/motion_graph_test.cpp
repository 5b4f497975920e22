#include <catch2/catch.hpp>
#include <functional>
#include <set>

#include "seqsim/core/error.hpp"
#include "seqsim/transitions/motion_graph.hpp"

using namespace seqsim;

namespace {

std::set<int> reachable(const MotionGraph& graph, int start, bool forward) {
  std::set<int> seen{start};
  std::vector<int> todo{start};
  while (!todo.empty()) {
    const int v = todo.back();
    todo.pop_back();
    for (const auto& e : graph.edges) {
      const int from = forward ? e.from : e.to, to = forward ? e.to : e.from;
      if (from == v && seen.insert(to).second) todo.push_back(to);
    }
  }
  return seen;
}

/// Two clips of 10 frames: A and B.
ClipLayout two_clips() {
  std::vector<std::string> clips;
  std::vector<int> frames;
  for (int k = 0; k < 10; ++k) clips.push_back("A"), frames.push_back(k);
  for (int k = 0; k < 10; ++k) clips.push_back("B"), frames.push_back(k);
  return ClipLayout::from_rows(clips, frames);
}

}  // namespace

TEST_CASE("the pruned motion graph is strongly connected and reports what pruning removed") {
  const ClipLayout layout = two_clips();
  // A7 ~ B2 (play on at B3) and B8 ~ A0 (play on at A1) make the loop A1..A7 B3..B8.
  const std::vector<Transition> transitions = {{7, 12, 0.1, 3}, {18, 0, 0.2, 3}};
  const MotionGraph graph = build_motion_graph(layout, transitions);
  CHECK(graph.nodes_before_pruning == 20);
  CHECK(graph.transitions.size() == 2);
  std::set<int> kept;
  for (int v = 0; v < 20; ++v)
    if (graph.kept[static_cast<std::size_t>(v)]) kept.insert(v);
  CHECK(kept == std::set<int>{1, 2, 3, 4, 5, 6, 7, 13, 14, 15, 16, 17, 18});
  for (int v : kept) {
    CHECK(reachable(graph, v, true) == kept);
    CHECK(reachable(graph, v, false) == kept);
  }
  const std::string dot = motion_graph_dot(graph, layout);
  CHECK(dot.find("A frames 1-7") != std::string::npos);
  CHECK(dot.find("B frames 3-8") != std::string::npos);
  CHECK(dot.find("color=red") != std::string::npos);
}

TEST_CASE("Dijkstra finds the known best path and pays the transition penalty") {
  const ClipLayout layout = two_clips();
  const std::vector<double> playback(20, 1.0);  // each frame step costs 1
  // Two ways from A1 to B8: A7 -> B3 (then B4..B8), or A2 -> B6 (then B7, B8), cheaper in frames.
  const std::vector<Transition> transitions = {{7, 12, 0.1, 0}, {2, 15, 0.5, 0}, {18, 0, 0.2, 0}};
  const MotionGraph graph = build_motion_graph(layout, transitions);
  const auto path = shortest_playlist(graph, layout, playback, 1, 18, 0.0);
  std::vector<int> rows;
  for (const auto& e : path) rows.push_back(e.row);
  CHECK(rows == std::vector<int>{1, 2, 16, 17, 18});
  CHECK(path[2].via_transition);
  // A high penalty per hop does not change a path that needs exactly one hop.
  CHECK(shortest_playlist(graph, layout, playback, 1, 18, 50.0).size() == 5);
  CHECK_THROWS_AS(shortest_playlist(graph, layout, playback, 0, 18, 0.0), Error);  // A0 was pruned
  CHECK_THROWS_AS(shortest_playlist(graph, layout, std::vector<double>(), 1, 18, 0.0), Error);  // no costs
}

TEST_CASE("a random walk is the same for the same seed, stays in the graph and blends after transitions") {
  const ClipLayout layout = two_clips();
  const std::vector<Transition> transitions = {{7, 12, 0.1, 3}, {18, 0, 0.2, 3}, {5, 14, 0.3, 3}};
  const MotionGraph graph = build_motion_graph(layout, transitions);
  const auto a = random_walk_playlist(graph, 3, 200, 11);
  const auto b = random_walk_playlist(graph, 3, 200, 11);
  REQUIRE(a.size() == 200);
  bool any_transition = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    CHECK(a[k].row == b[k].row);
    CHECK(graph.kept[static_cast<std::size_t>(a[k].row)]);
    any_transition = any_transition || a[k].via_transition;
  }
  CHECK(any_transition);
  std::vector<PlaylistEntry> playlist = a;
  assign_blend_weights(playlist, graph, layout);
  for (std::size_t k = 1; k < playlist.size(); ++k)
    if (playlist[k].via_transition && playlist[k - 1].row == 7 && playlist[k].row == 13) {
      CHECK(playlist[k].blend_from_row == 8);  // A continues after A7 while fading out
      CHECK(playlist[k].blend_weight == Approx(0.25));
    }
}
