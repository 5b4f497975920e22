// Curvature tensor (Rusinkiewicz 2004): closed forms on sphere, cylinder and torus, the sign
// convention, scale and rigid-motion behaviour.

#include <catch2/catch.hpp>
#include <cmath>

#include "seqsim/geometry/curvature.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "test_support.hpp"

using namespace seqsim;

TEST_CASE("a sphere of radius R has k1 = k2 = H = 1/R, positive for outward normals") {
  const double R = 2.0;
  const PrincipalCurvatures c = principal_curvatures(icosphere(4, R));
  CHECK_FALSE(c.flipped);
  CHECK(c.vertices_without_faces == 0);
  CHECK((c.mean.array() - 1.0 / R).abs().maxCoeff() < 0.01 / R);
  CHECK((c.k1.array() - 1.0 / R).abs().maxCoeff() < 0.01 / R);
  CHECK((c.k2.array() - 1.0 / R).abs().maxCoeff() < 0.01 / R);
  CHECK((c.k1.array() >= c.k2.array()).all());
}

TEST_CASE("the sign does not depend on the winding unless asked") {
  TriangleSoup inward = icosphere(3, 1.0);
  inward.F.col(1).swap(inward.F.col(2));
  const PrincipalCurvatures oriented = principal_curvatures(inward);
  CHECK(oriented.flipped);
  CHECK(oriented.mean.minCoeff() > 0.95);
  CurvatureOptions raw;
  raw.orient_outward = false;
  const PrincipalCurvatures as_wound = principal_curvatures(inward, raw);
  CHECK_FALSE(as_wound.flipped);
  CHECK(as_wound.mean.maxCoeff() < -0.95);
}

TEST_CASE("an open surface keeps the orientation of its winding in every frame") {
  // The upper cap of a sphere: open, so it has no inside to orient by. Wound inwards, its signed
  // volume is negative; flipping it would make its curvature positive in this frame and, as the
  // capture moves, negative in the next.
  const TriangleSoup sphere = icosphere(4, 1.0);
  TriangleSoup cap;
  cap.V = sphere.V;
  std::vector<int> kept;
  for (Eigen::Index f = 0; f < sphere.F.rows(); ++f)
    if ((sphere.V.row(sphere.F(f, 0)) + sphere.V.row(sphere.F(f, 1)) + sphere.V.row(sphere.F(f, 2)))(2) > 0.9)
      for (int k = 0; k < 3; ++k) kept.push_back(sphere.F(f, k));
  cap.F = Eigen::Map<const Faces>(kept.data(), static_cast<Eigen::Index>(kept.size() / 3), 3);
  REQUIRE(count_boundary_edges(cap.F) > 0);
  REQUIRE(count_boundary_edges(sphere.F) == 0);
  TriangleSoup inward = cap;
  inward.F.col(1).swap(inward.F.col(2));
  REQUIRE(signed_volume(inward) < 0.0);
  const PrincipalCurvatures outward_c = principal_curvatures(cap), inward_c = principal_curvatures(inward);
  CHECK_FALSE(inward_c.flipped);
  // Interior vertices (away from the cut, where the estimate is one-sided) have H = +-1.
  for (Eigen::Index v = 0; v < cap.V.rows(); ++v)
    if (cap.V(v, 2) > 0.6) {
      CHECK(outward_c.mean[v] == Approx(1.0).epsilon(0.02));
      CHECK(inward_c.mean[v] == Approx(-1.0).epsilon(0.02));
    }
}

TEST_CASE("a cylinder has k1 = 1/r and k2 = 0 on its side, with directions around and along") {
  const double r = 0.5, h = 2.0;
  const TriangleSoup mesh = cylinder(r, h, 96, 24);
  const PrincipalCurvatures c = principal_curvatures(mesh);
  int checked = 0;
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    const double z = mesh.V(v, 2), rho = std::hypot(mesh.V(v, 0), mesh.V(v, 1));
    if (std::abs(rho - r) > 1e-9 || std::abs(z) > 0.3 * h) continue;  // side vertices away from the rims
    ++checked;
    CHECK(c.k1[v] == Approx(1.0 / r).epsilon(0.01));
    CHECK(std::abs(c.k2[v]) < 0.01 / r);
    CHECK(std::abs(c.direction2(v, 2)) > 0.99);  // zero curvature along the axis
  }
  CHECK(checked > 100);
}

TEST_CASE("a torus: H = (1/a + 1/(R + a)) / 2 outside, (1/a - 1/(R - a)) / 2 inside") {
  const double R = 1.0, a = 0.3;
  const TriangleSoup mesh = torus(R, a, 192, 96);
  const PrincipalCurvatures c = principal_curvatures(mesh);
  int outer = 0, inner = 0;
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    const double rho = std::hypot(mesh.V(v, 0), mesh.V(v, 1));
    if (std::abs(mesh.V(v, 2)) > 1e-9) continue;
    if (std::abs(rho - (R + a)) < 1e-9) {
      ++outer;
      CHECK(c.mean[v] == Approx(0.5 * (1.0 / a + 1.0 / (R + a))).epsilon(0.01));
    } else if (std::abs(rho - (R - a)) < 1e-9) {
      ++inner;
      CHECK(c.mean[v] == Approx(0.5 * (1.0 / a - 1.0 / (R - a))).epsilon(0.02));
      CHECK(c.k2[v] == Approx(-1.0 / (R - a)).epsilon(0.02));
    }
  }
  CHECK(outer > 0);
  CHECK(inner > 0);
}

TEST_CASE("curvature scales as 1/s and is unchanged by rigid motion, over the test shapes") {
  for (const auto& shape : test::test_shapes()) {
    INFO(shape.name);
    const PrincipalCurvatures c = principal_curvatures(shape.mesh);
    const PrincipalCurvatures moved =
        principal_curvatures(transformed(shape.mesh, test::some_rotation(), Eigen::Vector3d(1, 2, 3), 3.0));
    const double scale = std::max(1.0, c.k1.cwiseAbs().maxCoeff());
    CHECK((3.0 * moved.k1 - c.k1).cwiseAbs().maxCoeff() < 1e-8 * scale);
    CHECK((3.0 * moved.k2 - c.k2).cwiseAbs().maxCoeff() < 1e-8 * scale);
  }
}
