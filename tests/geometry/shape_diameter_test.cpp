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
