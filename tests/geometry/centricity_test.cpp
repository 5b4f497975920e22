// Centricity (Gal, Shamir, Cohen-Or 2007, section V): the mean geodesic distance on the geodesic
// graph, against its closed form on a sphere.

#include <catch2/catch.hpp>

#include "seqsim/geometry/centricity.hpp"
#include "seqsim/geometry/primitives.hpp"

using namespace seqsim;

TEST_CASE("CF on a sphere is constant at pi R / 2 and short-cut edges bring graph distances closer to geodesics") {
  constexpr double pi = 3.14159265358979323846;
  const double R = 1.0;
  const TriangleSoup sphere = icosphere(3, R);
  CentricityOptions exact;
  exact.exact = true;
  const CentricityValues with = centricity(sphere, exact, 1);
  exact.shortcut_edges = false;
  const CentricityValues without = centricity(sphere, exact, 1);
  const double geodesic_mean = pi * R / 2.0;  // mean of R * angle over the sphere
  const double error_with = with.mean_distance.mean() / geodesic_mean - 1.0;
  const double error_without = without.mean_distance.mean() / geodesic_mean - 1.0;
  INFO("relative error with short-cuts " << error_with << ", without " << error_without);
  CHECK(error_with > -0.01);  // graph paths never cut through the volume
  CHECK(error_with < 0.05);
  CHECK(error_with < 0.6 * error_without);
  CHECK(with.normalized.minCoeff() > 0.98);
  CHECK(with.exact);
  CHECK(with.components == 1);
  CHECK(with.linking_edges == 0);
}
