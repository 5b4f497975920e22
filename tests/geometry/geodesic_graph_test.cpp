// The geodesic graph (Hilaga et al. 2001, 4.2; Gal, Shamir, Cohen-Or 2007, V): linking edges
// join separate components; its shortest paths are exactly Dijkstra's.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <vector>

#include "seqsim/core/random.hpp"
#include "seqsim/geometry/centricity.hpp"
#include "seqsim/geometry/geodesic_graph.hpp"
#include "seqsim/geometry/primitives.hpp"

using namespace seqsim;

TEST_CASE("the geodesic graph links every one of many components, and centricity on it is finite") {
  // A minimum spanning tree over the components has components - 1 edges.
  TriangleSoup many;
  const TriangleSoup unit = icosphere(1, 0.2);
  many.V.resize(unit.V.rows() * 30, 3);
  many.F.resize(unit.F.rows() * 30, 3);
  for (int k = 0; k < 30; ++k) {
    many.V.middleRows(k * unit.V.rows(), unit.V.rows()) = unit.V.rowwise() + Eigen::RowVector3d(k % 6, k / 6, 0.1 * k);
    many.F.middleRows(k * unit.F.rows(), unit.F.rows()) = unit.F.array() + static_cast<int>(k * unit.V.rows());
  }
  const GeodesicGraph graph(many);
  CHECK(graph.components() == 30);
  CHECK(graph.linking_edge_count() == 29);
  CHECK(centricity(graph, CentricityOptions{}, 1).normalized.allFinite());
}

namespace {

/// Textbook Dijkstra (a binary heap of (distance, vertex) pairs, stale entries skipped) over the
/// graph's arcs: the reference for GeodesicGraph::distances_from.
std::vector<double> reference_distances(const GeodesicGraph& graph, int source) {
  const auto n = static_cast<std::size_t>(graph.vertex_count());
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  dist[static_cast<std::size_t>(source)] = 0.0;
  heap.push({0.0, source});
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d > dist[static_cast<std::size_t>(v)]) continue;
    for (const auto& [t, length] : graph.arcs(v))
      if (d + length < dist[static_cast<std::size_t>(t)]) {
        dist[static_cast<std::size_t>(t)] = d + length;
        heap.push({d + length, t});
      }
  }
  return dist;
}

/// An icosphere with jittered vertices, some pulled almost onto a neighbour (edges from 1e-9 to
/// 1e-1 of the radius, and coincident ones), in shuffled vertex order, and a second small sphere
/// apart from it (a linking edge).
TriangleSoup irregular_mesh(std::uint64_t seed) {
  Rng rng(seed);
  const TriangleSoup big = icosphere(3, 1.0), small = icosphere(1, 0.3);
  TriangleSoup mesh;
  mesh.V.resize(big.V.rows() + small.V.rows(), 3);
  mesh.F.resize(big.F.rows() + small.F.rows(), 3);
  mesh.V << big.V, small.V.rowwise() + Eigen::RowVector3d(2.5, 0.0, 0.0);
  mesh.F << big.F, small.F.array() + static_cast<int>(big.V.rows());
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i)
    for (int k = 0; k < 3; ++k) mesh.V(i, k) += 0.02 * (rng.uniform() - 0.5);
  for (Eigen::Index f = 0; f < mesh.F.rows(); f += 7) {  // nearly collapse an edge of every 7th face
    const double t = std::pow(10.0, -9.0 * rng.uniform());
    mesh.V.row(mesh.F(f, 1)) = mesh.V.row(mesh.F(f, 0)) + t * (mesh.V.row(mesh.F(f, 1)) - mesh.V.row(mesh.F(f, 0)));
  }
  mesh.V.row(mesh.F(3, 2)) = mesh.V.row(mesh.F(3, 0));  // a zero-length edge
  std::vector<int> perm(static_cast<std::size_t>(mesh.V.rows()));
  std::iota(perm.begin(), perm.end(), 0);
  for (std::size_t i = perm.size() - 1; i > 0; --i)
    std::swap(perm[i], perm[static_cast<std::size_t>(rng.uniform() * static_cast<double>(i + 1)) % (i + 1)]);
  TriangleSoup shuffled = mesh;
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) shuffled.V.row(perm[static_cast<std::size_t>(i)]) = mesh.V.row(i);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) shuffled.F(f, k) = perm[static_cast<std::size_t>(mesh.F(f, k))];
  return shuffled;
}

}  // namespace

TEST_CASE("geodesic graph distances equal a textbook Dijkstra's bit for bit on irregular meshes") {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const TriangleSoup mesh = irregular_mesh(seed);
    for (const bool shortcuts : {true, false}) {
      const GeodesicGraph graph(mesh, shortcuts);
      REQUIRE(graph.components() == 2);
      REQUIRE(graph.linking_edge_count() == 1);
      GeodesicGraph::Scratch scratch;  // reused across sources, as centricity does
      std::vector<double> distances;
      for (int source = 0; source < graph.vertex_count(); source += 97) {
        graph.distances_from(source, distances, scratch);
        const std::vector<double> expected = reference_distances(graph, source);
        REQUIRE(distances.size() == expected.size());
        std::size_t differing = 0;
        for (std::size_t v = 0; v < expected.size(); ++v) differing += distances[v] != expected[v];
        INFO("seed " << seed << ", short-cuts " << shortcuts << ", source " << source);
        CHECK(differing == 0);
        CHECK(distances[static_cast<std::size_t>(source)] == 0.0);
      }
    }
  }
}

TEST_CASE("geodesic graph arcs are symmetric") {
  const GeodesicGraph graph(irregular_mesh(4));
  for (int v = 0; v < graph.vertex_count(); ++v)
    for (const auto& [t, length] : graph.arcs(v)) {
      const auto back = graph.arcs(t);
      CHECK(std::find(back.begin(), back.end(), std::make_pair(v, length)) != back.end());
    }
}
