#include "seqsim/transitions/motion_graph.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <queue>
#include <sstream>
#include <tuple>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"

namespace seqsim {
namespace {

/// Strongly connected components (Tarjan 1972), iterative so long sequences cannot overflow
/// the stack. Returns the component of each node.
std::vector<int> strongly_connected_components(int n, const std::vector<std::vector<int>>& successors,
                                               int& component_count) {
  std::vector<int> index(static_cast<std::size_t>(n), -1), low(static_cast<std::size_t>(n), 0),
      component(static_cast<std::size_t>(n), -1);
  std::vector<char> on_stack(static_cast<std::size_t>(n), 0);
  std::vector<int> stack;
  std::vector<std::pair<int, std::size_t>> call;  // node, next successor to visit
  int next_index = 0;
  component_count = 0;
  for (int root = 0; root < n; ++root) {
    if (index[static_cast<std::size_t>(root)] >= 0) continue;
    call.emplace_back(root, 0);
    while (!call.empty()) {
      auto& [v, child] = call.back();
      const auto vs = static_cast<std::size_t>(v);
      if (child == 0 && index[vs] < 0) {
        index[vs] = low[vs] = next_index++;
        stack.push_back(v);
        on_stack[vs] = 1;
      }
      if (child < successors[vs].size()) {
        const int w = successors[vs][child++];
        const auto ws = static_cast<std::size_t>(w);
        if (index[ws] < 0) {
          call.emplace_back(w, 0);
        } else if (on_stack[ws]) {
          low[vs] = std::min(low[vs], index[ws]);
        }
        continue;
      }
      if (low[vs] == index[vs]) {
        int w;
        do {
          w = stack.back();
          stack.pop_back();
          on_stack[static_cast<std::size_t>(w)] = 0;
          component[static_cast<std::size_t>(w)] = component_count;
        } while (w != v);
        ++component_count;
      }
      const int finished = v;
      call.pop_back();
      if (!call.empty()) {
        const auto parent = static_cast<std::size_t>(call.back().first);
        low[parent] = std::min(low[parent], low[static_cast<std::size_t>(finished)]);
      }
    }
  }
  return component;
}

}  // namespace

std::size_t MotionGraph::node_count() const { return static_cast<std::size_t>(std::count(kept.begin(), kept.end(), 1)); }

std::vector<int> MotionGraph::out_edges(int row) const {
  std::vector<int> out;
  const auto first = std::lower_bound(edges.begin(), edges.end(), row,
                                      [](const MotionGraphEdge& e, int r) { return e.from < r; });
  for (auto it = first; it != edges.end() && it->from == row; ++it) out.push_back(static_cast<int>(it - edges.begin()));
  return out;
}

MotionGraph build_motion_graph(const ClipLayout& layout, const std::vector<Transition>& transitions) {
  const int n = layout.rows();
  MotionGraph graph;
  graph.rows = static_cast<std::size_t>(n);
  std::vector<MotionGraphEdge> edges;
  for (int i = 0; i < n; ++i)
    if (layout.next_row(i) >= 0) edges.push_back({i, layout.next_row(i), -1});
  std::vector<Transition> usable;
  for (const Transition& t : transitions) {
    const int target = layout.next_row(t.to);
    if (target < 0) continue;
    usable.push_back(t);
    edges.push_back({t.from, target, static_cast<int>(usable.size()) - 1});
  }
  graph.nodes_before_pruning = static_cast<std::size_t>(n);
  graph.edges_before_pruning = edges.size();
  graph.transitions_before_pruning = usable.size();
  std::vector<std::vector<int>> successors(static_cast<std::size_t>(n));
  for (const auto& e : edges) successors[static_cast<std::size_t>(e.from)].push_back(e.to);
  int components = 0;
  const std::vector<int> component = strongly_connected_components(n, successors, components);
  graph.components_before_pruning = static_cast<std::size_t>(components);
  std::vector<int> size(static_cast<std::size_t>(components), 0), smallest_row(static_cast<std::size_t>(components), n);
  for (int v = 0; v < n; ++v) {
    ++size[static_cast<std::size_t>(component[static_cast<std::size_t>(v)])];
    smallest_row[static_cast<std::size_t>(component[static_cast<std::size_t>(v)])] =
        std::min(smallest_row[static_cast<std::size_t>(component[static_cast<std::size_t>(v)])], v);
  }
  int best = -1;
  for (int c = 0; c < components; ++c)
    if (best < 0 || size[static_cast<std::size_t>(c)] > size[static_cast<std::size_t>(best)] ||
        (size[static_cast<std::size_t>(c)] == size[static_cast<std::size_t>(best)] &&
         smallest_row[static_cast<std::size_t>(c)] < smallest_row[static_cast<std::size_t>(best)]))
      best = c;
  graph.kept.assign(static_cast<std::size_t>(n), 0);
  // A single node without a self-loop is not a cycle: then nothing can be walked forever.
  if (best >= 0 && size[static_cast<std::size_t>(best)] > 1)
    for (int v = 0; v < n; ++v) graph.kept[static_cast<std::size_t>(v)] = component[static_cast<std::size_t>(v)] == best;
  std::map<int, int> renumbered;
  for (const auto& e : edges) {
    if (!graph.kept[static_cast<std::size_t>(e.from)] || !graph.kept[static_cast<std::size_t>(e.to)]) continue;
    MotionGraphEdge kept_edge = e;
    if (e.transition >= 0) {
      auto [it, inserted] = renumbered.emplace(e.transition, static_cast<int>(graph.transitions.size()));
      if (inserted) graph.transitions.push_back(usable[static_cast<std::size_t>(e.transition)]);
      kept_edge.transition = it->second;
    }
    graph.edges.push_back(kept_edge);
  }
  std::sort(graph.edges.begin(), graph.edges.end(), [](const MotionGraphEdge& a, const MotionGraphEdge& b) {
    return std::tie(a.from, a.to, a.transition) < std::tie(b.from, b.to, b.transition);
  });
  return graph;
}

std::string motion_graph_dot(const MotionGraph& graph, const ClipLayout& layout) {
  const int n = static_cast<int>(graph.rows);
  // A segment starts at a clip's first kept frame, at every transition target, and after
  // every transition source: between those, playback is the only way on.
  std::vector<char> starts(static_cast<std::size_t>(n), 0);
  for (int v = 0; v < n; ++v) {
    if (!graph.kept[static_cast<std::size_t>(v)]) continue;
    const int previous = layout.row_at_offset(v, -1);
    if (previous < 0 || !graph.kept[static_cast<std::size_t>(previous)]) starts[static_cast<std::size_t>(v)] = 1;
  }
  for (const auto& e : graph.edges)
    if (e.transition >= 0) {
      starts[static_cast<std::size_t>(e.to)] = 1;
      const int after = layout.next_row(e.from);
      if (after >= 0) starts[static_cast<std::size_t>(after)] = 1;
    }
  std::vector<int> segment_of(static_cast<std::size_t>(n), -1);
  std::vector<std::pair<int, int>> segments;  // first and last row
  for (const auto& rows : layout.rows_of_clip)
    for (int v : rows) {
      if (!graph.kept[static_cast<std::size_t>(v)]) continue;
      if (starts[static_cast<std::size_t>(v)] || segments.empty()) segments.emplace_back(v, v);
      else segments.back().second = v;
      segment_of[static_cast<std::size_t>(v)] = static_cast<int>(segments.size()) - 1;
    }
  std::ostringstream dot;
  dot << "digraph motion_graph {\n  rankdir=LR;\n  node [shape=box];\n";
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const auto [first, last] = segments[s];
    dot << "  s" << s << " [label=\"" << layout.clip_names[static_cast<std::size_t>(layout.clip_of_row[static_cast<std::size_t>(first)])]
        << " frames " << layout.frame_of_row[static_cast<std::size_t>(first)] << "-"
        << layout.frame_of_row[static_cast<std::size_t>(last)] << "\"];\n";
  }
  for (const auto& e : graph.edges) {
    const int a = segment_of[static_cast<std::size_t>(e.from)], b = segment_of[static_cast<std::size_t>(e.to)];
    if (e.transition < 0) {
      if (a != b) dot << "  s" << a << " -> s" << b << ";\n";
    } else {
      dot << "  s" << a << " -> s" << b << " [color=red, label=\"" << graph.transitions[static_cast<std::size_t>(e.transition)].cost
          << "\"];\n";
    }
  }
  dot << "}\n";
  return dot.str();
}

std::vector<PlaylistEntry> shortest_playlist(const MotionGraph& graph, const ClipLayout& layout,
                                             const std::vector<double>& playback_cost, int start, int goal,
                                             double transition_penalty) {
  const int n = static_cast<int>(graph.rows);
  if (playback_cost.size() != graph.rows)
    throw Error("cheapest path: " + std::to_string(playback_cost.size()) + " playback costs for " +
                std::to_string(graph.rows) + " rows");
  for (int row : {start, goal})
    if (row < 0 || row >= n || !graph.kept[static_cast<std::size_t>(row)])
      throw Error("frame row " + std::to_string(row) + " is not in the pruned motion graph");
  const double infinity = std::numeric_limits<double>::infinity();
  std::vector<double> cost(static_cast<std::size_t>(n), infinity);
  std::vector<int> via(static_cast<std::size_t>(n), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  cost[static_cast<std::size_t>(start)] = 0.0;
  queue.emplace(0.0, start);
  while (!queue.empty()) {
    const auto [c, v] = queue.top();
    queue.pop();
    if (c > cost[static_cast<std::size_t>(v)]) continue;
    if (v == goal) break;
    for (int k : graph.out_edges(v)) {
      const MotionGraphEdge& e = graph.edges[static_cast<std::size_t>(k)];
      const double step = e.transition < 0
                              ? playback_cost[static_cast<std::size_t>(e.from)]  // e.to is next(e.from)
                              : graph.transitions[static_cast<std::size_t>(e.transition)].cost + transition_penalty;
      if (c + step < cost[static_cast<std::size_t>(e.to)]) {
        cost[static_cast<std::size_t>(e.to)] = c + step;
        via[static_cast<std::size_t>(e.to)] = k;
        queue.emplace(c + step, e.to);
      }
    }
  }
  if (start != goal && via[static_cast<std::size_t>(goal)] < 0) throw Error("the goal frame cannot be reached from the start frame");
  std::vector<PlaylistEntry> reversed;
  for (int v = goal; v != start || reversed.empty();) {
    const int k = via[static_cast<std::size_t>(v)];
    reversed.push_back({v, k >= 0 && graph.edges[static_cast<std::size_t>(k)].transition >= 0, -1, 1.0});
    if (v == start) break;
    v = graph.edges[static_cast<std::size_t>(k)].from;
  }
  if (reversed.back().row != start) reversed.push_back({start, false, -1, 1.0});
  std::vector<PlaylistEntry> playlist(reversed.rbegin(), reversed.rend());
  playlist.front().via_transition = false;
  assign_blend_weights(playlist, graph, layout);
  return playlist;
}

std::vector<PlaylistEntry> random_walk_playlist(const MotionGraph& graph, int start, int frames, std::uint64_t seed) {
  if (start < 0 || start >= static_cast<int>(graph.rows) || !graph.kept[static_cast<std::size_t>(start)])
    throw Error("frame row " + std::to_string(start) + " is not in the pruned motion graph");
  Rng rng(derive_seed(seed, 0, hash_name("random-walk")));
  std::vector<int> visits(graph.rows, 0);
  std::vector<PlaylistEntry> playlist{{start, false, -1, 1.0}};
  visits[static_cast<std::size_t>(start)] = 1;
  int v = start;
  while (static_cast<int>(playlist.size()) < frames) {
    const std::vector<int> out = graph.out_edges(v);
    int fewest = std::numeric_limits<int>::max();
    for (int k : out) fewest = std::min(fewest, visits[static_cast<std::size_t>(graph.edges[static_cast<std::size_t>(k)].to)]);
    std::vector<int> choices;
    for (int k : out)
      if (visits[static_cast<std::size_t>(graph.edges[static_cast<std::size_t>(k)].to)] == fewest) choices.push_back(k);
    // Every kept node has an out-edge: the graph is strongly connected.
    const int k = choices[static_cast<std::size_t>(rng.uniform() * static_cast<double>(choices.size()))];
    const MotionGraphEdge& e = graph.edges[static_cast<std::size_t>(k)];
    v = e.to;
    ++visits[static_cast<std::size_t>(v)];
    playlist.push_back({v, e.transition >= 0, -1, 1.0});
  }
  return playlist;
}

void assign_blend_weights(std::vector<PlaylistEntry>& playlist, const MotionGraph& graph, const ClipLayout& layout) {
  for (std::size_t k = 1; k < playlist.size(); ++k) {
    if (!playlist[k].via_transition) continue;
    // Find the transition that was taken: the edge previous -> this row.
    const int from = playlist[k - 1].row;
    int blend = 0;
    for (int e : graph.out_edges(from))
      if (graph.edges[static_cast<std::size_t>(e)].to == playlist[k].row && graph.edges[static_cast<std::size_t>(e)].transition >= 0)
        blend = graph.transitions[static_cast<std::size_t>(graph.edges[static_cast<std::size_t>(e)].transition)].blend_frames;
    for (int m = 1; m <= blend && k + static_cast<std::size_t>(m) - 1 < playlist.size(); ++m) {
      PlaylistEntry& entry = playlist[k + static_cast<std::size_t>(m) - 1];
      if (m > 1 && entry.via_transition) break;  // a new transition starts its own blend
      const int old_row = layout.row_at_offset(from, m);
      if (old_row < 0) break;
      entry.blend_from_row = old_row;
      entry.blend_weight = static_cast<double>(m) / (blend + 1);
    }
  }
}

}  // namespace seqsim
