// Shape diameter (Gal, Shamir, Cohen-Or 2007, section IV): the cone of rays, the outlier rule,
// and closed forms on a sphere and a long cylinder.

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "seqsim/geometry/primitives.hpp"
#include "seqsim/geometry/ray_scene.hpp"
#include "seqsim/geometry/shape_diameter.hpp"

using namespace seqsim;

namespace {
constexpr double pi = 3.14159265358979323846;
}  // namespace

TEST_CASE("the cone samples its cap uniformly and the outlier rule keeps the middle 60 percent") {
  const ShapeDiameterOptions options;
  const auto directions = cone_directions(options, 0.3);
  REQUIRE(directions.size() == 50);
  double mean_cos = 0.0;
  for (const auto& d : directions) {
    CHECK(d.norm() == Approx(1.0));
    CHECK(d.z() >= std::cos(pi / 3.0) - 1e-12);  // within 60 degrees of the axis
    mean_cos += d.z() / 50.0;
  }
  CHECK(mean_cos == Approx(0.75));  // uniform over the cap: cos theta uniform in [1/2, 1]
  std::vector<double> lengths;
  for (int k = 50; k >= 1; --k) lengths.push_back(k);
  CHECK(trimmed_mean(lengths, 0.1, 0.3) == Approx(20.5));  // 6..35 kept
  std::vector<double> one{3.0};
  CHECK(trimmed_mean(one, 0.1, 0.3) == 3.0);
}

TEST_CASE("DF of a sphere is the cone-averaged chord 2R cos(theta) under the sampling and outlier rule") {
  const double R = 1.5;
  const TriangleSoup sphere = icosphere(4, R);
  const RayScene scene(sphere);
  for (double angle : {120.0, 60.0}) {
    ShapeDiameterOptions options;
    options.cone_angle = angle;
    // Chords of a sphere are 2R cos(theta): the same trimmed mean over the pattern's polar angles.
    std::vector<double> chords;
    for (const auto& d : cone_directions(options)) chords.push_back(2.0 * R * d.z());
    const double expected = trimmed_mean(chords, options.trim_low, options.trim_high);
    // Continuous closed form: cos theta uniform on [c, 1] keeps quantiles 0.1..0.7, mean at 0.4.
    const double c = std::cos(angle * pi / 360.0);
    CHECK(expected == Approx(2.0 * R * (c + 0.4 * (1.0 - c))).epsilon(1e-3));
    const ShapeDiameterValues df = shape_diameter(sphere, scene, options, 3);
    INFO("cone " << angle << " expected " << expected);
    CHECK(df.counts.missed == 0);
    CHECK(df.counts.rejected == 0);
    CHECK(df.raw.minCoeff() == Approx(expected).epsilon(0.01));
    CHECK(df.raw.maxCoeff() == Approx(expected).epsilon(0.01));
    CHECK(df.normalized.minCoeff() > 0.99);
  }
  CHECK(2.0 * R * (0.5 + 0.4 * 0.5) == Approx(1.4 * R));  // the default cone: DF = 1.4 R
}

TEST_CASE("DF of a long cylinder away from the caps is the trimmed mean of its chords, about 0.91 of the diameter") {
  const double r = 0.5, height = 12.0;
  const TriangleSoup tube_mesh = cylinder(r, height, 64, 96);
  const ShapeDiameterOptions options;
  // An infinite cylinder's chord at polar angle theta and azimuth phi (from the circumference):
  // 2 r cos(theta) / (cos^2 theta + sin^2 theta cos^2 phi); averaged over the cone's azimuth.
  double reference = 0.0;
  const int turns = 360;
  for (int k = 0; k < turns; ++k) {
    std::vector<double> chords;
    for (const auto& d : cone_directions(options, 2.0 * pi * k / turns)) {
      const double cos_t = d.z(), sin_t = std::sqrt(1.0 - d.z() * d.z());
      const double cos_p = sin_t > 0.0 ? d.x() / sin_t : 1.0;
      chords.push_back(2.0 * r * cos_t / (cos_t * cos_t + sin_t * sin_t * cos_p * cos_p));
    }
    reference += trimmed_mean(chords, options.trim_low, options.trim_high) / turns;
  }
  CHECK(reference == Approx(0.912 * 2.0 * r).epsilon(0.01));
  const ShapeDiameterValues df = shape_diameter(tube_mesh, RayScene(tube_mesh), options, 5);
  double mean = 0.0;
  int count = 0;
  for (Eigen::Index i = 0; i < tube_mesh.V.rows(); ++i) {
    if (std::abs(tube_mesh.V(i, 2)) > height / 2 - 4 * r || std::abs(tube_mesh.V.row(i).head<2>().norm() - r) > 1e-9)
      continue;
    CHECK(df.smoothed[i] == Approx(reference).epsilon(0.03));
    mean += df.smoothed[i];
    ++count;
  }
  REQUIRE(count > 1000);
  CHECK(mean / count == Approx(reference).epsilon(0.01));
}

TEST_CASE("the area-weighted quantile: each vertex weighted by its faces' area") {
  // Two triangles of areas 0.5 and 1.5 sharing the edge 1-2: weights 0.5, 2, 2, 1.5 (of 6).
  TriangleSoup strip;
  strip.V.resize(5, 3);
  strip.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 2, 0, 9, 9, 9;  // vertex 4 in no face
  strip.F.resize(2, 3);
  strip.F << 0, 1, 2, 1, 3, 2;
  REQUIRE(face_areas(strip).sum() == Approx(2.0));
  Eigen::VectorXd values(5);
  values << 4.0, 1.0, 3.0, 2.0, 100.0;  // ascending: v1 (to 2/6), v3 (3.5/6), v2 (5.5/6), v0
  CHECK(area_weighted_quantile(strip, values, 0.3) == 1.0);
  CHECK(area_weighted_quantile(strip, values, 0.55) == 2.0);
  CHECK(area_weighted_quantile(strip, values, 0.6) == 3.0);
  CHECK(area_weighted_quantile(strip, values, 0.9) == 3.0);
  CHECK(area_weighted_quantile(strip, values, 1.0) == 4.0);  // the unreferenced 100 does not count
}

TEST_CASE("DF divided by a quantile: clamped above it, and one outlier vertex no longer moves every value") {
  const TriangleSoup tube_mesh = cylinder(0.5, 6.0, 48, 48);
  ShapeDiameterOptions paper;
  paper.normalization_quantile = 1.0;
  const ShapeDiameterValues by_max = shape_diameter(tube_mesh, RayScene(tube_mesh), paper, 5);
  CHECK(by_max.normalized.maxCoeff() == 1.0);
  CHECK((by_max.normalized - by_max.smoothed / by_max.smoothed.maxCoeff()).cwiseAbs().maxCoeff() == 0.0);

  ShapeDiameterOptions robust;
  robust.normalization_quantile = 0.9;
  const ShapeDiameterValues by_quantile = shape_diameter(tube_mesh, RayScene(tube_mesh), robust, 5);
  const double q = area_weighted_quantile(tube_mesh, by_quantile.smoothed, 0.9);
  CHECK(q < by_quantile.smoothed.maxCoeff());
  for (Eigen::Index i = 0; i < tube_mesh.V.rows(); ++i)
    CHECK(by_quantile.normalized[i] == std::min(by_quantile.smoothed[i] / q, 1.0));
  // The same rays: only the scale differs.
  CHECK(by_quantile.smoothed == by_max.smoothed);

  // One vertex ten times thicker moves the largest value tenfold, the 0.99 quantile hardly at all.
  Eigen::VectorXd outlier = by_max.smoothed;
  Eigen::Index middle = 0;
  for (Eigen::Index i = 0; i < tube_mesh.V.rows(); ++i)
    if (std::abs(tube_mesh.V(i, 2)) < std::abs(tube_mesh.V(middle, 2))) middle = i;
  outlier[middle] *= 10.0;
  CHECK(outlier.maxCoeff() > 5.0 * by_max.smoothed.maxCoeff());
  const double before = area_weighted_quantile(tube_mesh, by_max.smoothed, 0.99);
  const double after = area_weighted_quantile(tube_mesh, outlier, 0.99);
  CHECK(std::abs(after - before) < 0.01 * before);
  ShapeDiameterOptions zero;
  zero.normalization_quantile = 0.0;
  CHECK_THROWS_WITH(validate(zero, "df."),
                    Catch::Matchers::Contains("df.normalization_quantile must be in (0, 1]"));
}
