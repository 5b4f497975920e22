#pragma once
/// \file
/// The centricity function: each vertex's average geodesic distance to all vertices, divided by
/// its maximum over the mesh.
///
/// Gal, Shamir, Cohen-Or, "Pose-oblivious shape signature", IEEE TVCG 13(2), 2007, section V
/// (after Hilaga et al. 2001, whose integral of geodesic distance it is, unnormalised).

#include <cstdint>

#include "seqsim/geometry/geodesic_graph.hpp"

namespace seqsim {

struct CentricityOptions {
  /// true: exact, every vertex a Dijkstra source (all pairs, O(V^2 log V); the paper computes it
  /// exactly). false: fast, a quadrature of the same mean: the surface vertices are split into
  /// `sources` compact cells (farthest-point centres, each vertex in its nearest centre's cell),
  /// each cell into its connected pieces, and the mean is the sum over the pieces of the piece's
  /// share of the vertices times the distance from its central vertex (the member nearest the
  /// members' centroid), which is symmetric to the distance to it. A midpoint rule: the
  /// first-order error of a source off the centre cancels over the piece.
  bool exact = false;
  /// Cells in fast mode (one Dijkstra run per connected piece of a non-empty cell, so usually a
  /// few more runs than cells: 131 on average for 128 cells on a 10k-vertex capture); a
  /// mesh with no more surface vertices than this is done exactly. The default's error against
  /// exact mode is measured in docs/descriptors-pose-oblivious.md, "Measured".
  int sources = 128;
  /// Short-cut edges across adjacent triangles (Hilaga et al. 2001, 4.2; used by the paper).
  bool shortcut_edges = true;
};

/// \throw OptionError naming \p prefix (e.g. "cf.") and the bad field.
void validate(const CentricityOptions& options, const char* prefix);

struct CentricityValues {
  /// #V mean graph-geodesic distance to the surface's vertices, in mesh units (0 for a vertex in
  /// no face).
  Eigen::VectorXd mean_distance;
  /// #V mean_distance / max(mean_distance), in (0, 1]: the CF of the paper.
  Eigen::VectorXd normalized;
  int sources = 0;  ///< Dijkstra runs made (fast mode: the cells' connected pieces)
  bool exact = false;
  int components = 0;           ///< connected components of the mesh
  std::size_t linking_edges = 0;  ///< edges added to connect them
};

/// The CF of \p mesh; in fast mode the first farthest-point centre is drawn with
/// derive_seed(seed, 0, 0, 0), the rest of the cells and sources follow from it. Sums run in
/// a fixed order, so the result does not depend on the thread count.
/// \throw NumericalError for a mesh with no face.
CentricityValues centricity(const TriangleSoup& mesh, const CentricityOptions& options, std::uint64_t seed);

/// The same on a graph already built (e.g. to compare modes on one graph).
CentricityValues centricity(const GeodesicGraph& graph, const CentricityOptions& options, std::uint64_t seed);

}  // namespace seqsim
