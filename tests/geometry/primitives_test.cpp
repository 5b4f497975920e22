#include <catch2/catch.hpp>
#include <Eigen/Geometry>
#include <map>

#include "seqsim/geometry/primitives.hpp"
#include "seqsim/geometry/signed_volume.hpp"
#include "test_support.hpp"

using namespace seqsim;

namespace {
/// Every directed edge once and its reverse once: closed, consistently oriented 2-manifold.
bool closed_and_oriented(const TriangleSoup& mesh) {
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++directed[{mesh.F(f, k), mesh.F(f, (k + 1) % 3)}];
  for (const auto& [edge, count] : directed)
    if (count != 1 || directed.count({edge.second, edge.first}) == 0) return false;
  return true;
}
}  // namespace

TEST_CASE("primitive shapes are closed, outward oriented and have their analytic area and volume") {
  const TriangleSoup sphere = icosphere(5, 2.0);
  CHECK(face_areas(sphere).sum() == Approx(4 * M_PI * 4.0).epsilon(2e-3));
  CHECK(signed_volume(sphere) == Approx(4.0 / 3.0 * M_PI * 8.0).epsilon(3e-3));
  const TriangleSoup cube = box(Eigen::Vector3d(1, 2, 3), 4);
  CHECK(face_areas(cube).sum() == Approx(2 * (2 + 3 + 6)));
  CHECK(signed_volume(cube) == Approx(6.0));
  const TriangleSoup tube = cylinder(0.5, 2.0, 256, 8);
  CHECK(face_areas(tube).sum() == Approx(2 * M_PI * 0.5 * 2.0 + 2 * M_PI * 0.25).epsilon(1e-3));
  CHECK(signed_volume(tube) == Approx(M_PI * 0.25 * 2.0).epsilon(1e-3));
  const TriangleSoup ring = torus(1.0, 0.25, 256, 128);
  CHECK(face_areas(ring).sum() == Approx(4 * M_PI * M_PI * 1.0 * 0.25).epsilon(1e-3));
  CHECK(signed_volume(ring) == Approx(2 * M_PI * M_PI * 1.0 * 0.0625).epsilon(1e-3));
  for (const auto& shape : test::test_shapes()) {
    INFO(shape.name);
    CHECK(closed_and_oriented(shape.mesh));
    CHECK(signed_volume(shape.mesh) > 0.0);
  }
}

TEST_CASE("the centroid-ball diameter is rigid-motion invariant and scales with the shape") {
  for (const auto& shape : test::test_shapes()) {
    INFO(shape.name);
    const double L = centroid_ball_diameter(shape.mesh);
    CHECK(centroid_ball_diameter(transformed(shape.mesh, test::some_rotation(), Eigen::Vector3d(1, 2, 3))) ==
          Approx(L));
    CHECK(centroid_ball_diameter(transformed(shape.mesh, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 3.0)) ==
          Approx(3 * L));
  }
  CHECK(centroid_ball_diameter(box(Eigen::Vector3d(1, 1, 1), 2)) == Approx(std::sqrt(3.0)));
}
