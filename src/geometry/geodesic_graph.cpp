#include "seqsim/geometry/geodesic_graph.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <nanoflann.hpp>
#include <numeric>
#include <tuple>

namespace seqsim {
namespace {

struct Edge {
  int a, b;
  double length;
};

/// Union-find with path halving.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int x) {
    while (parent_[static_cast<std::size_t>(x)] != x) {
      auto& p = parent_[static_cast<std::size_t>(x)];
      p = parent_[static_cast<std::size_t>(p)];
      x = p;
    }
    return x;
  }
  bool unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    parent_[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    return true;
  }

 private:
  std::vector<int> parent_;
};

/// Points of a vertex subset, as a nanoflann dataset.
struct VertexSubset {
  const Vertices* V;
  std::vector<int> indices;
  std::size_t kdtree_get_point_count() const { return indices.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return (*V)(indices[i], static_cast<Eigen::Index>(dim));
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};
using SubsetTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, VertexSubset>,
                                                       VertexSubset, 3, std::size_t>;

/// The closest pair (one vertex of \p from, one in \p tree) by querying every vertex of \p from.
Edge closest_pair(const Vertices& V, const std::vector<int>& from, const VertexSubset& to, const SubsetTree& tree) {
  Edge best{-1, -1, std::numeric_limits<double>::infinity()};
  for (int v : from) {
    const double query[3] = {V(v, 0), V(v, 1), V(v, 2)};
    std::size_t index = 0;
    double squared = 0.0;
    if (tree.knnSearch(query, 1, &index, &squared) == 1 && squared < best.length) {
      best = {v, to.indices[index], squared};
    }
  }
  best.length = std::sqrt(best.length);
  return best;
}

/// Linking edges (section V of the pose-oblivious paper: "linking-edges to connect different
/// components"): Kruskal's minimum spanning tree over candidate pairs of components, each
/// weighted by its closest vertex pair. Candidates are every pair for up to 9 components, else
/// each component with its 8 nearest by centroid; components still apart are then linked to the
/// largest group by their closest pair, so the graph always ends up connected.
std::vector<Edge> linking_edges(const Vertices& V, const std::vector<std::vector<int>>& components) {
  const std::size_t c = components.size();
  std::vector<Edge> links;
  if (c < 2) return links;
  std::vector<VertexSubset> sets(c);
  std::vector<std::unique_ptr<SubsetTree>> trees(c);
  Vertices centroids(static_cast<Eigen::Index>(c), 3);
  for (std::size_t k = 0; k < c; ++k) {
    sets[k] = {&V, components[k]};
    trees[k] = std::make_unique<SubsetTree>(3, sets[k], nanoflann::KDTreeSingleIndexAdaptorParams(16));
    Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
    for (int v : components[k]) sum += V.row(v);
    centroids.row(static_cast<Eigen::Index>(k)) = sum / static_cast<double>(components[k].size());
  }
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  constexpr std::size_t nearest = 8;
  if (c <= nearest + 1) {
    for (std::size_t i = 0; i < c; ++i)
      for (std::size_t j = i + 1; j < c; ++j) pairs.emplace_back(i, j);
  } else {
    VertexSubset all{&centroids, std::vector<int>(c)};
    std::iota(all.indices.begin(), all.indices.end(), 0);
    const SubsetTree tree(3, all, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    std::vector<std::size_t> found(nearest + 1);
    std::vector<double> squared(nearest + 1);
    for (std::size_t i = 0; i < c; ++i) {
      const double query[3] = {centroids(static_cast<Eigen::Index>(i), 0), centroids(static_cast<Eigen::Index>(i), 1),
                               centroids(static_cast<Eigen::Index>(i), 2)};
      const std::size_t n = tree.knnSearch(query, nearest + 1, found.data(), squared.data());
      for (std::size_t k = 0; k < n; ++k)
        if (found[k] != i) pairs.emplace_back(std::min(i, found[k]), std::max(i, found[k]));
    }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  }
  std::vector<std::tuple<double, std::size_t, std::size_t, Edge>> candidates;
  for (const auto& [i, j] : pairs) {
    // Query from the smaller component into the larger one's tree.
    const bool i_smaller = components[i].size() <= components[j].size();
    const std::size_t from = i_smaller ? i : j, to = i_smaller ? j : i;
    const Edge e = closest_pair(V, components[from], sets[to], *trees[to]);
    candidates.emplace_back(e.length, i, j, e);
  }
  std::sort(candidates.begin(), candidates.end(), [](const auto& x, const auto& y) {
    return std::tie(std::get<0>(x), std::get<1>(x), std::get<2>(x)) < std::tie(std::get<0>(y), std::get<1>(y), std::get<2>(y));
  });
  DisjointSets groups(c);
  for (const auto& [length, i, j, e] : candidates)
    if (groups.unite(static_cast<int>(i), static_cast<int>(j))) links.push_back(e);
  if (links.size() + 1 == c) return links;

  // Fallback: link every remaining group to the group of the largest component.
  std::size_t largest = 0;
  for (std::size_t k = 1; k < c; ++k)
    if (components[k].size() > components[largest].size()) largest = k;
  VertexSubset main{&V, {}};
  std::vector<std::vector<int>> others(c);
  for (std::size_t k = 0; k < c; ++k) {
    auto& target = groups.find(static_cast<int>(k)) == groups.find(static_cast<int>(largest))
                       ? main.indices
                       : others[static_cast<std::size_t>(groups.find(static_cast<int>(k)))];
    target.insert(target.end(), components[k].begin(), components[k].end());
  }
  const SubsetTree main_tree(3, main, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  for (const auto& group : others)
    if (!group.empty()) links.push_back(closest_pair(V, group, main, main_tree));
  return links;
}

}  // namespace

GeodesicGraph::GeodesicGraph(const TriangleSoup& mesh, bool shortcut_edges, bool link_components)
    : positions_(mesh.V) {
  const auto n = static_cast<std::size_t>(mesh.V.rows());
  const Vertices& V = mesh.V;
  on_surface_.assign(n, 0);
  // Half-edges keyed by their undirected edge, to find each edge's triangles.
  struct Corner {
    int low, high, face, opposite;
  };
  std::vector<Corner> corners;
  corners.reserve(static_cast<std::size_t>(mesh.F.rows()) * 3);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3), c = mesh.F(f, (k + 2) % 3);
      corners.push_back({std::min(a, b), std::max(a, b), static_cast<int>(f), c});
      on_surface_[static_cast<std::size_t>(a)] = 1;
    }
  std::sort(corners.begin(), corners.end(), [](const Corner& x, const Corner& y) {
    return std::tie(x.low, x.high, x.face) < std::tie(y.low, y.high, y.face);
  });
  surface_vertices_ = static_cast<int>(std::count(on_surface_.begin(), on_surface_.end(), 1));

  std::vector<Edge> edges;
  DisjointSets sets(n);
  for (std::size_t first = 0; first < corners.size();) {
    std::size_t last = first;
    while (last < corners.size() && corners[last].low == corners[first].low && corners[last].high == corners[first].high)
      ++last;
    const int a = corners[first].low, b = corners[first].high;
    if (a != b) {
      edges.push_back({a, b, (V.row(a) - V.row(b)).norm()});
      ++mesh_edges_;
      sets.unite(a, b);
    }
    if (shortcut_edges && a != b) {
      // Every pair of triangles on this edge (two on a manifold edge).
      for (std::size_t i = first; i < last; ++i)
        for (std::size_t j = i + 1; j < last; ++j) {
          const int c = corners[i].opposite, d = corners[j].opposite;
          if (c == d || c == a || c == b || d == a || d == b) continue;
          // Unfold: put the shared edge on the x axis from A (origin) to B; C above, D below.
          const Eigen::Vector3d A = V.row(a), B = V.row(b), C = V.row(c), D = V.row(d);
          const Eigen::Vector3d axis = B - A;
          const double length = axis.norm();
          if (!(length > 0.0)) continue;
          const Eigen::Vector3d u = axis / length;
          const double cx = (C - A).dot(u), cy = ((C - A) - cx * u).norm();
          const double dx = (D - A).dot(u), dy = -((D - A) - dx * u).norm();
          if (!(cy > 0.0) || !(dy < 0.0)) continue;
          // Where the segment C-D crosses the x axis; inside (0, length) means it crosses AB.
          const double x = cx + (dx - cx) * cy / (cy - dy);
          if (!(x > 0.0 && x < length)) continue;
          edges.push_back({c, d, std::hypot(cx - dx, cy - dy)});
          ++shortcut_edges_;
        }
    }
    first = last;
  }

  // Components of the surface (vertices in faces only).
  std::vector<std::vector<int>> components;
  {
    std::vector<int> component_of(n, -1);
    for (std::size_t v = 0; v < n; ++v) {
      if (!on_surface_[v]) continue;
      const auto root = static_cast<std::size_t>(sets.find(static_cast<int>(v)));
      if (component_of[root] < 0) {
        component_of[root] = static_cast<int>(components.size());
        components.emplace_back();
      }
      components[static_cast<std::size_t>(component_of[root])].push_back(static_cast<int>(v));
    }
  }
  components_ = static_cast<int>(components.size());
  if (link_components) {
    for (const Edge& e : linking_edges(V, components)) {
      edges.push_back(e);
      ++linking_edges_;
    }
  }

  // Compressed sparse rows, both directions.
  offsets_.assign(n + 1, 0);
  for (const Edge& e : edges) {
    ++offsets_[static_cast<std::size_t>(e.a) + 1];
    ++offsets_[static_cast<std::size_t>(e.b) + 1];
  }
  std::partial_sum(offsets_.begin(), offsets_.end(), offsets_.begin());
  arcs_.resize(offsets_.back());
  std::vector<std::size_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (const Edge& e : edges) {
    arcs_[fill[static_cast<std::size_t>(e.a)]++] = {e.b, e.length};
    arcs_[fill[static_cast<std::size_t>(e.b)]++] = {e.a, e.length};
  }
}

void GeodesicGraph::distances_from(int source, std::vector<double>& distances, Scratch& scratch) const {
  const auto n = static_cast<std::size_t>(vertex_count());
  distances.assign(n, std::numeric_limits<double>::infinity());
  // Dijkstra with an indexed 4-ary heap and decrease-key: each vertex enters the heap once (a
  // lazy binary heap of (distance, vertex) pairs took 1.6x as long on the crane frame).
  std::vector<int>& heap = scratch.heap;
  std::vector<int>& position = scratch.position;
  heap.clear();
  position.assign(n, -1);
  double* dist = distances.data();
  auto sift_up = [&](std::size_t i) {
    const int v = heap[i];
    const double key = dist[v];
    while (i > 0) {
      const std::size_t parent = (i - 1) / 4;
      if (!(key < dist[heap[parent]])) break;
      heap[i] = heap[parent];
      position[static_cast<std::size_t>(heap[i])] = static_cast<int>(i);
      i = parent;
    }
    heap[i] = v;
    position[static_cast<std::size_t>(v)] = static_cast<int>(i);
  };
  auto sift_down = [&](std::size_t i) {
    const std::size_t size = heap.size();
    const int v = heap[i];
    const double key = dist[v];
    for (;;) {
      const std::size_t first = 4 * i + 1;
      if (first >= size) break;
      std::size_t best = first;
      const std::size_t last = std::min(first + 4, size);
      for (std::size_t c = first + 1; c < last; ++c)
        if (dist[heap[c]] < dist[heap[best]]) best = c;
      if (!(dist[heap[best]] < key)) break;
      heap[i] = heap[best];
      position[static_cast<std::size_t>(heap[i])] = static_cast<int>(i);
      i = best;
    }
    heap[i] = v;
    position[static_cast<std::size_t>(v)] = static_cast<int>(i);
  };
  dist[source] = 0.0;
  heap.push_back(source);
  position[static_cast<std::size_t>(source)] = 0;
  while (!heap.empty()) {
    const int v = heap.front();
    position[static_cast<std::size_t>(v)] = -2;  // settled
    heap.front() = heap.back();
    heap.pop_back();
    if (!heap.empty()) sift_down(0);
    const double d = dist[v];
    const Arc* end = arcs_.data() + offsets_[static_cast<std::size_t>(v) + 1];
    for (const Arc* arc = arcs_.data() + offsets_[static_cast<std::size_t>(v)]; arc != end; ++arc) {
      const double candidate = d + arc->length;
      if (candidate < dist[arc->target]) {
        dist[arc->target] = candidate;
        const int at = position[static_cast<std::size_t>(arc->target)];
        if (at == -1) {
          heap.push_back(arc->target);
          sift_up(heap.size() - 1);
        } else if (at >= 0) {
          sift_up(static_cast<std::size_t>(at));  // settled vertices (-2) never improve
        }
      }
    }
  }
}

}  // namespace seqsim
