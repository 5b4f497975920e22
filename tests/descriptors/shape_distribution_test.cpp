#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "descriptor_checks.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/descriptors/d1_shape_distribution.hpp"
#include "seqsim/descriptors/d2_shape_distribution.hpp"
#include "seqsim/descriptors/sampled_histogram.hpp"
#include "seqsim/descriptors/shape_histogram.hpp"
#include "seqsim/descriptors/shape_histogram_descriptor.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "test_support.hpp"

using namespace seqsim;

TEST_CASE("D2 of a sphere follows the density d / (2 R^2) on [0, 2R]") {
  const double R = 0.8;
  const TriangleSoup sphere = icosphere(5, R);
  const D2ShapeDistribution d2;
  const Eigen::VectorXd h = test::describe_frame(d2, sphere);
  REQUIRE(h.size() == 64);
  CHECK(h.sum() == Approx(1.0));
  const double L = centroid_ball_diameter(sphere);
  REQUIRE(L == Approx(2 * R));
  const double width = 1.2 * L / 64;
  double worst = 0.0;
  for (int k = 0; k < 64; ++k) {
    const double a = std::min(k * width, 2 * R), b = std::min((k + 1) * width, 2 * R);
    const double expected = (b * b - a * a) / (4 * R * R);
    worst = std::max(worst, std::abs(h[k] - expected));
  }
  // One million pairs: sampling noise about 2e-4 per bin; the facets shorten chords slightly.
  CHECK(worst < 1.5e-3);
}

TEST_CASE("D1 of a sphere puts all the mass in the bin of R") {
  const double R = 1.3;
  const D1ShapeDistribution d1;
  const Eigen::VectorXd h = test::describe_frame(d1, icosphere(4, R));
  // Range 0.6 L = 1.2 R over 64 bins: R falls in bin floor(64 / 1.2) = 53.
  CHECK(h[53] > 0.999);
  CHECK(h.sum() == Approx(1.0));
}

TEST_CASE("D1 of a torus matches the closed-form area distribution of distances") {
  // Torus (R, a): distance^2 = R^2 + a^2 + 2 R a cos v, area element a (R + a cos v) du dv, so
  // P(distance <= s) = [R (2 pi - 2 t) - 2 a sin t] / (2 pi R) with t = acos((s^2 - R^2 - a^2) / (2 R a)).
  const double R = 1.0, a = 0.3;
  const auto cdf = [&](double s) {
    const double c = std::clamp((s * s - R * R - a * a) / (2 * R * a), -1.0, 1.0);
    const double t = std::acos(c);
    return (R * (2 * M_PI - 2 * t) - 2 * a * std::sin(t)) / (2 * M_PI * R);
  };
  D1Parameters params;
  params.bins = 16;
  const Eigen::VectorXd h = test::describe_frame(D1ShapeDistribution(params), torus(R, a, 192, 96));
  const double upper = 0.6 * 2 * (R + a);
  for (int k = 0; k < 16; ++k) {
    const double expected = cdf((k + 1) * upper / 16) - cdf(k * upper / 16);
    CHECK(h[k] == Approx(expected).margin(3e-3));
  }
}

TEST_CASE("D1 and D2 are invariant to rigid motion, uniform scale and vertex order") {
  const D2ShapeDistribution d2;
  const D1ShapeDistribution d1;
  for (const auto& shape : test::test_shapes()) {
    for (const Descriptor* descriptor : {static_cast<const Descriptor*>(&d2), static_cast<const Descriptor*>(&d1)}) {
      INFO(shape.name << " " << descriptor->name());
      const Eigen::VectorXd base = test::describe_frame(*descriptor, shape.mesh);
      const TriangleSoup moved = transformed(shape.mesh, test::some_rotation(), Eigen::Vector3d(3, -1, 2));
      const TriangleSoup scaled = transformed(shape.mesh, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 2.5);
      // Same seed, same triangles: a rigidly moved or scaled copy draws the moved samples.
      CHECK(descriptor->distance(base, test::describe_frame(*descriptor, moved)) < 2e-3);
      CHECK(descriptor->distance(base, test::describe_frame(*descriptor, scaled)) < 2e-3);
      // Relabelled vertices draw other samples: equal up to sampling noise (about 1.4e-3).
      CHECK(descriptor->distance(base, test::describe_frame(*descriptor, test::relabelled(shape.mesh))) < 5e-3);
    }
  }
}

TEST_CASE("D2 tells different shapes apart well beyond its sampling noise") {
  const D2ShapeDistribution d2;
  const auto shapes = test::test_shapes();
  for (std::size_t i = 0; i < shapes.size(); ++i)
    for (std::size_t j = i + 1; j < shapes.size(); ++j) {
      INFO(shapes[i].name << " vs " << shapes[j].name);
      CHECK(d2.distance(test::describe_frame(d2, shapes[i].mesh), test::describe_frame(d2, shapes[j].mesh)) > 0.02);
    }
}

TEST_CASE("D2 is deterministic for a seed and varies with it") {
  const D2ShapeDistribution d2;
  const TriangleSoup mesh = torus(1.0, 0.4, 48, 24);
  CHECK(test::describe_frame(d2, mesh, 3) == test::describe_frame(d2, mesh, 3));
  CHECK(test::describe_frame(d2, mesh, 3) != test::describe_frame(d2, mesh, 4));
}

TEST_CASE("D2 rejects bad parameters and a surface without area") {
  D2ShapeDistribution d2;
  CHECK_THROWS_AS(d2.set_parameter("bins", "0"), OptionError);
  CHECK_THROWS_AS(d2.set_parameter("samples", "many"), OptionError);
  CHECK_THROWS_AS(d2.set_parameter("nonsense", "1"), OptionError);
  d2.set_parameter("samples", "1000");
  CHECK(d2.params().samples == 1000);
  TriangleSoup flat;
  flat.V = Vertices::Zero(3, 3);
  flat.F = Faces(1, 3);
  flat.F << 0, 1, 2;
  const FrameContext frame(flat, 0, 1, 1.0);
  CHECK_THROWS_AS(d2.compute(frame), NumericalError);
}

TEST_CASE("histogram bins clamp far values and refuse NaN") {
  CHECK(clamped_bin(0.5, 1.0, 4) == 2);
  CHECK(clamped_bin(-3.0, 1.0, 4) == 0);
  CHECK(clamped_bin(1.0, 1.0, 4) == 3);
  // Beyond int range once scaled: a frame 1e9 times the run's first, or a tiny range.
  CHECK(clamped_bin(1e300, 1.0, 4) == 3);
  CHECK(clamped_bin(1.0, 4.9e-324, 64) == 63);
  CHECK(clamped_bin(std::numeric_limits<double>::infinity(), 1.0, 4) == 3);
  CHECK_THROWS_AS(clamped_bin(std::nan(""), 1.0, 4), NumericalError);
  CHECK_THROWS_AS(clamped_bin(0.0, 0.0, 4), NumericalError);  // 0 / 0
}

TEST_CASE("a real parameter must be a finite number of normal magnitude") {
  D2ShapeDistribution d2;
  for (const char* value : {"inf", "-inf", "nan", "1e-320", "1e400"}) {
    INFO(value);
    CHECK_THROWS_AS(d2.set_parameter("range", value), OptionError);
  }
  CHECK(d2.params().range == D2Parameters{}.range);  // a refused value leaves it as it was
  d2.set_parameter("range", "1e-300");
  CHECK(d2.params().range == 1e-300);
}

TEST_CASE("D1 and D2 and the surface shell histogram bin the one shared surface sample of a frame") {
  const TriangleSoup mesh = torus(1.0, 0.4, 48, 24);
  const FrameContext frame(mesh, 2, 5, RunContext::from_first_frame(mesh));
  D1ShapeDistribution d1;
  d1.set_parameter("bins", "10");
  d1.set_parameter("radius", "0.6");
  const ShapeHistogram shell(HistogramSampling::surface, HistogramPartition::shells);
  // Same points, same bins: the two histograms agree to the last bit.
  CHECK(d1.compute(frame) == shell.compute(frame));

  // D2 pairs point k of that sample with point k + 1, the last with the first.
  const D2ShapeDistribution d2;
  const Vertices& points = shared_surface_points(frame, 1'000'000).points;
  REQUIRE(points.rows() == 1'000'000);
  const double upper = 1.2 * frame.reference_length();
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(64);
  for (Eigen::Index k = 0; k < points.rows(); ++k)
    expected[clamped_bin((points.row(k) - points.row((k + 1) % points.rows())).norm(), upper, 64)] += 1.0;
  CHECK(d2.compute(frame) == expected / static_cast<double>(points.rows()));

  // Another seed draws another sample.
  const FrameContext other(mesh, 3, 6, RunContext::from_first_frame(mesh));
  CHECK(shared_surface_points(other, 1000).points != shared_surface_points(frame, 1000).points);
  // A smaller sample is the same stream's first points (fixed chunks, one generator each).
  CHECK(shared_surface_points(frame, 1000).points == points.topRows(1000));
}
