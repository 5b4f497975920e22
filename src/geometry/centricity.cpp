#include "seqsim/geometry/centricity.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"

namespace seqsim {
namespace {

/// Splits \p subset into \p cells compact cells: farthest-point sampling of cell centres (the
/// first one a random vertex), each vertex in the cell of its nearest centre (Euclidean).
/// \return the cell of each entry of \p subset.
std::vector<int> farthest_point_cells(const Vertices& V, const std::vector<int>& subset, std::size_t cells, Rng& rng) {
  const std::size_t n = subset.size();
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
  std::vector<int> cell(n, 0);
  std::size_t centre = std::min(n - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(n)));
  for (std::size_t c = 0; c < cells; ++c) {
    const Eigen::RowVector3d p = V.row(subset[centre]);
    std::size_t farthest = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double d = (V.row(subset[k]) - p).squaredNorm();
      if (d < nearest[k]) {
        nearest[k] = d;
        cell[k] = static_cast<int>(c);
      }
      if (nearest[k] > nearest[farthest]) farthest = k;
    }
    centre = farthest;
  }
  return cell;
}

}  // namespace

void validate(const CentricityOptions& o, const char* prefix) {
  const std::string p = prefix;
  if (o.sources < 1) throw OptionError(p + "sources must be at least 1");
}

CentricityValues centricity(const TriangleSoup& mesh, const CentricityOptions& options, std::uint64_t seed) {
  validate(options, "");
  if (mesh.F.rows() == 0) throw NumericalError("centricity: the mesh has no face");
  const GeodesicGraph graph(mesh, options.shortcut_edges, true);
  return centricity(graph, options, seed);
}

CentricityValues centricity(const GeodesicGraph& graph, const CentricityOptions& options, std::uint64_t seed) {
  validate(options, "");
  const auto n = static_cast<std::size_t>(graph.vertex_count());
  std::vector<int> surface;
  for (std::size_t v = 0; v < n; ++v)
    if (graph.on_surface()[v]) surface.push_back(static_cast<int>(v));
  if (surface.empty()) throw NumericalError("centricity: the mesh has no face");
  const double surface_count = static_cast<double>(surface.size());

  CentricityValues result;
  result.components = graph.components();
  result.linking_edges = graph.linking_edge_count();
  result.mean_distance = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  bool unreachable = false;

  if (options.exact || static_cast<std::size_t>(options.sources) >= surface.size()) {
    // Exact: each vertex's own Dijkstra gives its mean directly, so no sum crosses threads.
    result.exact = true;
    result.sources = static_cast<int>(surface.size());
    std::vector<char> bad(surface.size(), 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, surface.size(), 4), [&](const tbb::blocked_range<std::size_t>& r) {
      GeodesicGraph::Scratch scratch;
      std::vector<double> distances;
      for (std::size_t k = r.begin(); k != r.end(); ++k) {
        graph.distances_from(surface[k], distances, scratch);
        double sum = 0.0;
        for (int v : surface) sum += distances[static_cast<std::size_t>(v)];
        if (!std::isfinite(sum)) bad[k] = 1;
        result.mean_distance[surface[k]] = sum / surface_count;
      }
    });
    for (char b : bad) unreachable = unreachable || b;
  } else {
    // Fast: a midpoint rule over compact pieces of the surface. The surface vertices are split
    // into `sources` cells (farthest-point centres, nearest-centre cells), each cell into its
    // connected pieces (a Euclidean cell can take in parts that are near in space but far apart
    // on the surface, such as two legs); each piece contributes its share of the vertices times
    // the distance from its central vertex, which by symmetry stands for the mean distance from
    // v to the piece's vertices. With the source at the piece's centre the first-order error of
    // the distance across the piece cancels (measured: with half as many cells, a smaller
    // histogram error than one random source per cell, docs/descriptors-pose-oblivious.md). Sums
    // run in fixed chunks added in chunk order.
    Rng rng(derive_seed(seed, 0, 0, 0));
    const auto count = static_cast<std::size_t>(options.sources);
    const std::vector<int> cell = farthest_point_cells(graph.positions(), surface, count, rng);
    std::vector<int> cell_of(n, -1);
    for (std::size_t k = 0; k < surface.size(); ++k) cell_of[static_cast<std::size_t>(surface[k])] = cell[k];
    std::vector<std::vector<int>> members(count);
    for (std::size_t k = 0; k < surface.size(); ++k) members[static_cast<std::size_t>(cell[k])].push_back(surface[k]);
    std::vector<int> sources;
    std::vector<double> weights;
    // The source of a set of vertices: the member nearest their centroid. Members within a
    // relative 1e-9 of the nearest tie and the smallest index wins, so that a rotated or scaled
    // copy of the mesh, whose distances round differently, picks the same vertex (the two
    // members of a two-vertex piece always tie).
    std::vector<double> distance;  // of a set's members to its centroid, squared
    const auto add_source = [&](const std::vector<int>& set) {
      Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();
      for (const int v : set) centroid += graph.positions().row(v);
      centroid /= static_cast<double>(set.size());
      distance.resize(set.size());
      for (std::size_t k = 0; k < set.size(); ++k) distance[k] = (graph.positions().row(set[k]) - centroid).squaredNorm();
      const auto [nearest, farthest] = std::minmax_element(distance.begin(), distance.end());
      const double tie = *nearest + 1e-9 * *farthest;
      int central = -1;
      for (std::size_t k = 0; k < set.size(); ++k)
        if (distance[k] <= tie && (central < 0 || set[k] < central)) central = set[k];
      sources.push_back(central);
      weights.push_back(static_cast<double>(set.size()) / surface_count);
    };
    // At most this many pieces per cell: a cell of a fragmented mesh (a soup of separate
    // triangles, joined only by the graph's linking edges) could otherwise split into hundreds.
    // Past it, the largest keep their own source and the rest share one.
    constexpr std::size_t most_pieces = 4;
    std::vector<char> reached(n, 0);
    std::vector<std::vector<int>> pieces;
    for (std::size_t c = 0; c < count; ++c) {
      pieces.clear();
      for (const int start : members[c]) {
        if (reached[static_cast<std::size_t>(start)]) continue;
        std::vector<int>& piece = pieces.emplace_back(1, start);  // breadth first over the arcs that stay in the cell
        reached[static_cast<std::size_t>(start)] = 1;
        for (std::size_t i = 0; i < piece.size(); ++i) {
          const auto [first, last] = graph.neighbors(piece[i]);
          for (const int* u = first; u != last; ++u)
            if (!reached[static_cast<std::size_t>(*u)] && cell_of[static_cast<std::size_t>(*u)] == static_cast<int>(c)) {
              reached[static_cast<std::size_t>(*u)] = 1;
              piece.push_back(*u);
            }
        }
      }
      if (pieces.size() > most_pieces) {
        // Largest first (ties: the piece found first), the rest into the last.
        std::stable_sort(pieces.begin(), pieces.end(), [](const auto& x, const auto& y) { return x.size() > y.size(); });
        for (std::size_t k = most_pieces; k < pieces.size(); ++k)
          pieces[most_pieces - 1].insert(pieces[most_pieces - 1].end(), pieces[k].begin(), pieces[k].end());
        pieces.resize(most_pieces);
      }
      for (const auto& piece : pieces) add_source(piece);
    }
    result.exact = false;
    result.sources = static_cast<int>(sources.size());
    const std::size_t used = sources.size();
    const std::size_t chunk = std::max<std::size_t>(1, (used + 63) / 64);
    const std::size_t chunks = (used + chunk - 1) / chunk;
    std::vector<std::vector<double>> partial(chunks);
    tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) {
      GeodesicGraph::Scratch scratch;
      std::vector<double> distances;
      std::vector<double>& sum = partial[c];
      sum.assign(n, 0.0);
      for (std::size_t k = c * chunk; k < std::min(used, (c + 1) * chunk); ++k) {
        graph.distances_from(sources[k], distances, scratch);
        for (int v : surface) sum[static_cast<std::size_t>(v)] += weights[k] * distances[static_cast<std::size_t>(v)];
      }
    });
    for (const auto& sum : partial)
      for (int v : surface) result.mean_distance[v] += sum[static_cast<std::size_t>(v)];
    for (int v : surface) unreachable = unreachable || !std::isfinite(result.mean_distance[v]);
  }
  if (unreachable) throw NumericalError("centricity: some vertices cannot reach others (graph not connected)");
  const double maximum = result.mean_distance.maxCoeff();
  if (!(maximum > 0.0)) throw NumericalError("centricity: every geodesic distance is zero");
  result.normalized = result.mean_distance / maximum;
  return result;
}

}  // namespace seqsim
