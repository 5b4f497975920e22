// The geodesic graph (Hilaga et al. 2001, 4.2; Gal, Shamir, Cohen-Or 2007, V): linking edges
// join separate components.

#include <catch2/catch.hpp>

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
