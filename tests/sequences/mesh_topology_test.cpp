#include <catch2/catch.hpp>

#include "seqsim/geometry/primitives.hpp"
#include "seqsim/sequences/mesh_topology.hpp"
#include "test_support.hpp"

using namespace seqsim;

namespace {

TriangleSoup without_last_face(TriangleSoup mesh) {
  mesh.F.conservativeResize(mesh.F.rows() - 1, 3);
  return mesh;
}

/// Both meshes in one soup, the second's indices shifted.
TriangleSoup joined(const TriangleSoup& a, const TriangleSoup& b) {
  TriangleSoup m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V << a.V, b.V;
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  return m;
}

}  // namespace

TEST_CASE("Closed test shapes are closed manifolds with the right genus") {
  for (const auto& shape : test::test_shapes()) {
    INFO(shape.name);
    const ManifoldReport report = check_closed_manifold(shape.mesh);
    CHECK(report.is_closed_manifold());
    CHECK(report.genus() == (shape.name == "torus" ? 1 : 0));
  }
}

TEST_CASE("A missing face opens three edges") {
  const ManifoldReport report = check_closed_manifold(without_last_face(icosphere(2)));
  CHECK_FALSE(report.is_closed_manifold());
  CHECK(report.open_or_shared_edges == 3);
}

TEST_CASE("A flipped face repeats its directed edges") {
  TriangleSoup mesh = icosphere(2);
  mesh.F.row(0) = Eigen::RowVector3i(mesh.F(0, 0), mesh.F(0, 2), mesh.F(0, 1));
  const ManifoldReport report = check_closed_manifold(mesh);
  CHECK_FALSE(report.is_closed_manifold());
  CHECK(report.repeated_directed_edges == 3);
  CHECK(report.open_or_shared_edges == 0);
}

TEST_CASE("Two spheres touching at one vertex make a non-manifold vertex") {
  const TriangleSoup a = icosphere(1);
  TriangleSoup b = icosphere(1);
  // Glue: replace b's vertex 0 by a's vertex 0 in b's faces (after the join, index 0).
  TriangleSoup m = joined(a, b);
  const int glued = static_cast<int>(a.V.rows());
  for (Eigen::Index f = a.F.rows(); f < m.F.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      if (m.F(f, c) == glued) m.F(f, c) = 0;
  const ManifoldReport report = check_closed_manifold(m);
  CHECK(report.non_manifold_vertices == 1);
  CHECK(report.components == 1);
  CHECK(report.unreferenced_vertices == 1);
  CHECK(report.open_or_shared_edges == 0);
  CHECK_FALSE(report.is_closed_manifold());
}

TEST_CASE("Largest component keeps the bigger piece, renumbered in order") {
  const TriangleSoup small = icosphere(1, 0.5), big = icosphere(3, 1.0);
  const TriangleSoup both = joined(small, big);
  CHECK(check_closed_manifold(both).components == 2);
  const TriangleSoup kept = largest_component(both);
  CHECK(kept.V.rows() == big.V.rows());
  CHECK(kept.F == big.F);
  CHECK(kept.V.isApprox(big.V));
  CHECK(check_closed_manifold(kept).is_closed_manifold());
}
