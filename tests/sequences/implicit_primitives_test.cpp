#include <catch2/catch.hpp>
#include <cmath>

#include "seqsim/sequences/implicit_primitives.hpp"

using namespace seqsim;

TEST_CASE("Round cone with equal radii is a capsule: distance to the segment minus the radius") {
  const RoundCone capsule{{0, 0, 0}, {0, 2, 0}, 0.5, 0.5};
  CHECK(signed_distance(capsule, {1.5, 1.0, 0.0}) == Approx(1.0));   // beside the shaft
  CHECK(signed_distance(capsule, {0.0, 3.0, 0.0}) == Approx(0.5));   // above the top cap
  CHECK(signed_distance(capsule, {0.0, -1.0, 0.0}) == Approx(0.5));  // below the bottom cap
  CHECK(signed_distance(capsule, {0.0, 1.0, 0.0}) == Approx(-0.5));  // on the axis, inside
  CHECK(signed_distance(capsule, {0.3, 2.4, 0.0}) == Approx(0.0).margin(1e-12));  // on the cap
}

TEST_CASE("Round cone distance is exact on its tapered side and at both end spheres") {
  // Radii 1 at a = 0 and 0.5 at b = (0, 4, 0): the side is tangent to both spheres.
  const RoundCone cone{{0, 0, 0}, {0, 4, 0}, 1.0, 0.5};
  CHECK(signed_distance(cone, {0, -3, 0}) == Approx(2.0));  // from sphere a
  CHECK(signed_distance(cone, {0, 6, 0}) == Approx(1.5));   // from sphere b
  // The side's outward normal tilts up by asin((1 - 0.5) / 4); a point along that normal from
  // the tangent point of sphere a is at exactly that distance.
  const double tilt = std::asin(0.5 / 4.0);
  const Eigen::Vector3d tangent(std::cos(tilt), std::sin(tilt), 0.0);
  CHECK(signed_distance(cone, tangent * 1.7) == Approx(0.7));
}

TEST_CASE("Round cone with coincident centres is a sphere") {
  const RoundCone sphere{{1, 2, 3}, {1, 2, 3}, 0.5, 0.5};
  CHECK(signed_distance(sphere, {1, 2, 5}) == Approx(1.5));
  CHECK(signed_distance(sphere, {1, 2, 3}) == Approx(-0.5));
}

TEST_CASE("Smooth minimum equals the minimum when the values are far apart and undercuts it by k/4 at most") {
  CHECK(smooth_min(1.0, 3.0, 0.5) == 1.0);
  CHECK(smooth_min(3.0, 1.0, 0.5) == 1.0);
  CHECK(smooth_min(1.0, 1.0, 0.4) == Approx(0.9));  // equal values: min - k / 4
  CHECK(smooth_min(1.0, 1.2, 0.4) < 1.0);
  CHECK(smooth_min(1.0, 1.2, 0.4) > 0.9);
}

TEST_CASE("Round cone bounding box holds both end spheres") {
  const RoundCone cone{{0, 0, 0}, {1, 0, 0}, 0.3, 0.1};
  const Eigen::AlignedBox3d box = bounding_box(cone);
  CHECK(box.min().x() == Approx(-0.3));
  CHECK(box.max().x() == Approx(1.1));
  CHECK(box.max().y() == Approx(0.3));
}
