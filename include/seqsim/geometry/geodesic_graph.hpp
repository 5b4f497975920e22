#pragma once
/// \file
/// Approximate geodesic distances: Dijkstra on the mesh's edge graph, improved with short-cut
/// edges across pairs of adjacent triangles, with linking edges that join separate components.
///
/// Hilaga, Shinagawa, Kohmura, Kunii, "Topology matching for fully automatic similarity
/// estimation of 3D shapes", SIGGRAPH 2001, section 4.2 (short-cut edges); used by Gal, Shamir,
/// Cohen-Or, "Pose-oblivious shape signature", TVCG 2007, section V (with linking edges).

#include <cstdint>
#include <utility>
#include <vector>

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

/// A symmetric weighted graph on the mesh vertices in compressed sparse rows.
class GeodesicGraph {
 public:
  /// Edges: every mesh edge (its length); with \p shortcut_edges, for every pair of triangles
  /// sharing an edge, one between the two opposite corners whose length is their distance with
  /// the two triangles unfolded into a plane, when that straight segment crosses the shared edge
  /// (otherwise the shortest path is already the two mesh edges through the nearer endpoint);
  /// with \p link_components, the fewest edges that connect all components, each between the
  /// closest pair of vertices of two components (a minimum spanning tree over nearby components,
  /// see geodesic_graph.cpp). Vertices in no face stay isolated.
  explicit GeodesicGraph(const TriangleSoup& mesh, bool shortcut_edges = true, bool link_components = true);

  Eigen::Index vertex_count() const { return static_cast<Eigen::Index>(offsets_.size()) - 1; }
  /// The mesh's vertex positions (#V x 3).
  const Vertices& positions() const { return positions_; }
  /// Vertices that belong to a face (the vertices CF averages over).
  const std::vector<char>& on_surface() const { return on_surface_; }
  int surface_vertex_count() const { return surface_vertices_; }

  /// Connected components of the mesh (vertices in no face not counted), and edges of each kind.
  int components() const { return components_; }
  std::size_t mesh_edge_count() const { return mesh_edges_; }
  std::size_t shortcut_edge_count() const { return shortcut_edges_; }
  std::size_t linking_edge_count() const { return linking_edges_; }

  /// Reusable buffers for distances_from(), one per thread.
  struct Scratch {
    std::vector<std::vector<int>> buckets;  // the bucket queue of distances_from()
    std::vector<double> expanded;           // the distance each vertex was last expanded with
    std::vector<int> improved;              // the arcs' targets that one expansion improved
  };
  /// Shortest-path lengths from \p source to every vertex (infinity where unreachable) into
  /// \p distances (resized to vertex_count()): exactly Dijkstra's, the smallest sum over all paths
  /// of their arc lengths added in path order (label-correcting with a bucket queue, see the
  /// source).
  void distances_from(int source, std::vector<double>& distances, Scratch& scratch) const;
  /// The targets of the arcs leaving vertex \p v, as the range [first, second).
  std::pair<const int*, const int*> neighbors(int v) const {
    const auto i = static_cast<std::size_t>(v);
    return {targets_.data() + offsets_[i], targets_.data() + offsets_[i + 1]};
  }
  /// The arcs leaving mesh vertex \p v: (mesh vertex, length), for tests.
  std::vector<std::pair<int, double>> arcs(int v) const;

 private:
  Vertices positions_;
  std::vector<std::size_t> offsets_;  // #V + 1
  std::vector<int> targets_;          // the arcs leaving vertex v: [offsets_[v], offsets_[v + 1])
  std::vector<double> lengths_;
  double bucket_width_ = 1.0;  // of the shortest-path bucket queue
  std::vector<char> on_surface_;
  int surface_vertices_ = 0;
  int components_ = 0;
  std::size_t mesh_edges_ = 0, shortcut_edges_ = 0, linking_edges_ = 0;
};

}  // namespace seqsim
