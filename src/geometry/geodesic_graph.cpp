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

/// The bucket width of the shortest-path queue: the 30% quantile of the positive arc lengths, so
/// that few vertices improve again inside the bucket they are expanded in (on the crane frame
/// each vertex was expanded 1.002 times; 2%, 30% and 60% quantiles took 1.1, 1.0 and 1.15 times
/// as long), but at least 1/4096 of \p extent (the bounding box diagonal), so that a mesh of many
/// tiny edges does not need a huge number of buckets.
double bucket_width(std::vector<double> lengths, double extent) {
  lengths.erase(std::remove_if(lengths.begin(), lengths.end(), [](double l) { return !(l > 0.0); }), lengths.end());
  if (lengths.empty()) return 1.0;
  const auto at = lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() * 3 / 10);
  std::nth_element(lengths.begin(), at, lengths.end());
  const double width = std::max(*at, extent / 4096.0);
  return std::isfinite(width) && width > 0.0 ? width : 1.0;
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
  targets_.resize(offsets_.back());
  lengths_.resize(offsets_.back());
  std::vector<std::size_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (const Edge& e : edges) {
    const std::size_t at_a = fill[static_cast<std::size_t>(e.a)]++, at_b = fill[static_cast<std::size_t>(e.b)]++;
    targets_[at_a] = e.b;
    lengths_[at_a] = e.length;
    targets_[at_b] = e.a;
    lengths_[at_b] = e.length;
  }
  const double extent = n ? (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm() : 0.0;
  bucket_width_ = bucket_width(lengths_, extent);
}

std::vector<std::pair<int, double>> GeodesicGraph::arcs(int v) const {
  std::vector<std::pair<int, double>> result;
  const auto i = static_cast<std::size_t>(v);
  for (std::size_t k = offsets_[i]; k < offsets_[i + 1]; ++k) result.emplace_back(targets_[k], lengths_[k]);
  return result;
}

void GeodesicGraph::distances_from(int source, std::vector<double>& distances, Scratch& scratch) const {
  const auto n = static_cast<std::size_t>(vertex_count());
  distances.assign(n, std::numeric_limits<double>::infinity());
  // Label-correcting shortest paths with a bucket queue of width bucket_width_ (Dial; Dinitz;
  // the sequential form of Meyer and Sanders' delta-stepping): bucket b holds the vertices whose
  // distance fell into [b w, (b + 1) w) when they improved. Buckets are emptied in increasing
  // order; a vertex is expanded when taken with a distance it was not yet expanded with, so one
  // that improves again inside the current bucket is expanded again. Relaxing never lowers a
  // distance below the current bucket (lengths are non-negative), so once the last bucket is
  // empty no arc can shorten any distance. The result is then exactly the one Dijkstra gives:
  // every distance is the smallest value over all paths of the lengths added in path order
  // (floating-point addition is monotone), whatever order the vertices were expanded in.
  std::vector<std::vector<int>>& buckets = scratch.buckets;
  std::vector<double>& expanded = scratch.expanded;
  std::vector<int>& improved = scratch.improved;
  expanded.assign(n, std::numeric_limits<double>::infinity());
  for (auto& bucket : buckets) bucket.clear();
  double* dist = distances.data();
  double* done = expanded.data();
  const int* targets = targets_.data();
  const double* lengths = lengths_.data();
  const std::size_t* offsets = offsets_.data();
  const double inverse_width = 1.0 / bucket_width_;
  // Arcs are prefetched for the vertex this many places ahead in the bucket (the arc arrays
  // outgrow a core's L2 cache; 4 gained about 15% on the crane frame, 2, 8 and 16 less).
  constexpr std::size_t lookahead = 4;
  dist[source] = 0.0;
  if (buckets.empty()) buckets.emplace_back();
  buckets[0].push_back(source);
  for (std::size_t b = 0; b < buckets.size(); ++b) {
    for (std::size_t j = 0; j < buckets[b].size(); ++j) {
      const int v = buckets[b][j];
      if (j + lookahead < buckets[b].size()) {
        const std::size_t ahead = offsets[buckets[b][j + lookahead]];
        __builtin_prefetch(targets + ahead);
        __builtin_prefetch(lengths + ahead);
      }
      const double d = dist[v];
      if (done[v] == d) continue;  // expanded with this distance already
      done[v] = d;
      // Relax without branches (which of them improve is unpredictable), noting the improved.
      const std::size_t first = offsets[v], end = offsets[v + 1];
      if (end - first > improved.size()) improved.resize(end - first);
      int* noted = improved.data();
      std::size_t count = 0;
      for (std::size_t k = first; k != end; ++k) {
        const int t = targets[k];
        const double candidate = d + lengths[k];
        const double current = dist[t];
        const bool better = candidate < current;
        dist[t] = better ? candidate : current;
        noted[count] = t;
        count += better;
      }
      for (std::size_t i = 0; i < count; ++i) {
        const int t = noted[i];
        const auto slot = static_cast<std::size_t>(dist[t] * inverse_width);
        if (slot >= buckets.size()) buckets.resize(slot + 1);
        buckets[slot].push_back(t);
      }
    }
  }
}

}  // namespace seqsim
