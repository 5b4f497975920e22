// Centricity (Gal, Shamir, Cohen-Or 2007, section V): the mean geodesic distance on the geodesic
// graph, against its closed form on a sphere.

#include <catch2/catch.hpp>

#include "body_test_shapes.hpp"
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

TEST_CASE("CF fast mode gives each connected piece of a cell its own central source") {
  // A U: two parallel arms 0.3 apart (surfaces 0.1 apart) joined by a half circle. With few
  // cells, most Euclidean cells take in both arms, which are up to 4 apart along the surface.
  constexpr double pi = 3.14159265358979323846;
  const double arm = 2.0, bend = 0.15, length = 2.0 * arm + pi * bend;
  const auto curve = [&](double s) -> Eigen::Vector3d {
    const double t = s * length;
    if (t < arm) return {arm - t, 0.0, 0.0};
    if (t < arm + pi * bend) {
      const double a = (t - arm) / bend;
      return {-bend * std::sin(a), 0.0, bend - bend * std::cos(a)};
    }
    return {t - arm - pi * bend, 0.0, 2.0 * bend};
  };
  const TriangleSoup u = test::tube(curve, [](double) { return 0.1; }, 200, 16);
  const GeodesicGraph graph(u);
  CentricityOptions exact;
  exact.exact = true;
  const CentricityValues truth = centricity(graph, exact, 1);
  CentricityOptions fast;
  fast.sources = 12;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const CentricityValues estimate = centricity(graph, fast, seed);
    CHECK_FALSE(estimate.exact);
    CHECK(estimate.sources > fast.sources);  // cells straddling both arms were split
    const double worst = (estimate.normalized - truth.normalized).cwiseAbs().maxCoeff();
    INFO("seed " << seed << ": " << estimate.sources << " sources, largest per-vertex error " << worst);
    CHECK(worst < 0.02);
  }
}

TEST_CASE("CF fast mode keeps at most four sources per cell on a soup of separate triangles") {
  // Every triangle its own component: the graph joins them only by linking edges, and a cell
  // can split into many pieces. The largest three keep their sources, the rest share one.
  const TriangleSoup sphere = icosphere(2);
  TriangleSoup soup;
  soup.V.resize(3 * sphere.F.rows(), 3);
  soup.F.resize(sphere.F.rows(), 3);
  for (Eigen::Index f = 0; f < sphere.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      soup.V.row(3 * f + c) = sphere.V.row(sphere.F(f, c));
      soup.F(f, c) = static_cast<int>(3 * f + c);
    }
  const GeodesicGraph graph(soup);
  REQUIRE(graph.components() == sphere.F.rows());
  CentricityOptions fast;
  fast.sources = 16;
  const CentricityValues estimate = centricity(graph, fast, 1);
  CHECK_FALSE(estimate.exact);
  CHECK(estimate.sources > fast.sources);
  CHECK(estimate.sources <= 4 * fast.sources);
  CHECK(estimate.normalized.allFinite());
  CHECK(estimate.normalized.maxCoeff() == 1.0);
}
