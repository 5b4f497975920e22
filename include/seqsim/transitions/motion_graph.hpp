#pragma once
/// \file
/// The motion graph: frames as nodes, playback and transitions as edges, pruned to its largest
/// strongly connected component so that a walk never reaches a dead end (Kovar, Gleicher,
/// Pighin, "Motion graphs", SIGGRAPH 2002, section 4).

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "seqsim/transitions/clip_layout.hpp"
#include "seqsim/transitions/transition_search.hpp"

namespace seqsim {

/// `from` -> `to`: frame `to` may be shown right after frame `from`.
struct MotionGraphEdge {
  int from = 0;
  int to = 0;
  int transition = -1;  ///< index into MotionGraph::transitions, -1 for playing on
};

struct MotionGraph {
  std::vector<char> kept;  ///< per row: in the pruned graph
  std::vector<MotionGraphEdge> edges;  ///< edges of the pruned graph, sorted by (from, to)
  std::vector<Transition> transitions;  ///< the transitions that survived pruning
  std::size_t rows = 0;
  std::size_t nodes_before_pruning = 0;
  std::size_t edges_before_pruning = 0;
  std::size_t transitions_before_pruning = 0;
  std::size_t components_before_pruning = 0;  ///< strongly connected components

  std::size_t node_count() const;
  /// Outgoing edges of a row (indices into edges).
  std::vector<int> out_edges(int row) const;
};

/// Playback edges i -> next(i) within each clip, and for each transition from -> next(to)
/// (after jumping, playback continues behind the matching frame; transitions whose target is
/// the last frame of its clip lead nowhere and are dropped). Then everything outside the
/// largest strongly connected component (ties: the one with the smallest row) is removed.
MotionGraph build_motion_graph(const ClipLayout& layout, const std::vector<Transition>& transitions);

/// Graphviz text of the graph with frames merged into segments (runs of playback between
/// transition points), labelled "clip frames a-b"; transition edges carry their cost.
std::string motion_graph_dot(const MotionGraph& graph, const ClipLayout& layout);

/// One output frame of a playlist.
struct PlaylistEntry {
  int row = 0;
  bool via_transition = false;  ///< this frame was reached by a transition edge
  int blend_from_row = -1;      ///< row of the clip being faded out, -1 when none
  double blend_weight = 1.0;    ///< weight of `row` in the cross-fade (1 = no blend)
};

/// Cheapest frame sequence from \p start to \p goal (Dijkstra): playing on i -> next(i) costs
/// \p playback_cost[i] (D_w(i, next(i)), TransitionSearchResult::playback), a transition costs
/// its D_w plus \p transition_penalty, so a path hops only when it pays. \throw Error when
/// goal cannot be reached from start in the pruned graph, or \p playback_cost is not one cost
/// per row.
std::vector<PlaylistEntry> shortest_playlist(const MotionGraph& graph, const ClipLayout& layout,
                                             const std::vector<double>& playback_cost, int start, int goal,
                                             double transition_penalty);

/// A walk of \p frames frames from \p start that avoids repeating itself: each step takes the
/// out-edge whose target was visited least often (ties broken by a generator seeded with \p seed).
std::vector<PlaylistEntry> random_walk_playlist(const MotionGraph& graph, int start, int frames, std::uint64_t seed);

/// Fills blend_from_row / blend_weight: over the `blend_frames` frames after each transition the
/// old clip (continuing after the transition's `from`) fades out linearly.
void assign_blend_weights(std::vector<PlaylistEntry>& playlist, const MotionGraph& graph, const ClipLayout& layout);

}  // namespace seqsim
