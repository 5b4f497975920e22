#pragma once
/// \file
/// Checking that a triangle mesh is one closed, consistently oriented 2-manifold, and keeping
/// its largest connected piece.

#include <cstddef>

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

/// What check_closed_manifold found; every count is zero for a closed oriented 2-manifold.
struct ManifoldReport {
  std::size_t degenerate_faces = 0;       ///< faces with a repeated corner
  std::size_t open_or_shared_edges = 0;   ///< undirected edges not used by exactly two faces
  std::size_t repeated_directed_edges = 0; ///< directed edges used by more than one face (flipped faces)
  std::size_t non_manifold_vertices = 0;  ///< vertices whose faces form several fans (pinch points)
  std::size_t unreferenced_vertices = 0;  ///< vertex rows no face uses
  std::size_t components = 0;             ///< vertex-connected pieces
  long euler_characteristic = 0;          ///< V - E + F over referenced vertices (2 for a sphere)

  /// Closed, oriented, manifold and in one piece.
  bool is_closed_manifold() const {
    return degenerate_faces == 0 && open_or_shared_edges == 0 && repeated_directed_edges == 0 &&
           non_manifold_vertices == 0 && components == 1;
  }
  /// Genus of a closed orientable surface, (2 - chi) / 2; meaningful when is_closed_manifold().
  long genus() const { return (2 - euler_characteristic) / 2; }
};

/// Topology of \p mesh: edges, orientation, vertex fans, components.
ManifoldReport check_closed_manifold(const TriangleSoup& mesh);

/// The vertex-connected component with the most faces (the first such on ties), its vertices
/// renumbered in their original order; unreferenced vertices are dropped.
TriangleSoup largest_component(const TriangleSoup& mesh);

}  // namespace seqsim
