#include <catch2/catch.hpp>
#include <cmath>

#include "descriptor_checks.hpp"
#include "seqsim/descriptors/shape_histogram_descriptor.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "test_support.hpp"

using namespace seqsim;

TEST_CASE("shell histogram of a sphere has all its area in the shell of R") {
  const ShapeHistogram shell(HistogramSampling::surface, HistogramPartition::shells);
  const Eigen::VectorXd h = test::describe_frame(shell, icosphere(4, 2.0));
  REQUIRE(h.size() == 10);
  // Outer radius 0.6 L = 1.2 R over 10 shells: R is in shell floor(10 / 1.2) = 8.
  CHECK(h[8] > 0.999);
  CHECK(h.sum() == Approx(1.0));
}

TEST_CASE("shell histogram of a closed cylinder matches its closed-form area fractions") {
  // Side: distance sqrt(r^2 + z^2), z uniform on [-h/2, h/2]. Caps: sqrt(rho^2 + h^2/4), rho with
  // density 2 rho / r^2. Weighted by the side area 2 pi r h and the caps' 2 pi r^2.
  const double r = 0.5, height = 2.0;
  const double side = 2 * M_PI * r * height, caps = 2 * M_PI * r * r;
  const auto cdf = [&](double s) {
    const double side_part = s < r ? 0.0 : std::min(1.0, std::sqrt(s * s - r * r) / (height / 2));
    const double cap_part = s < height / 2 ? 0.0 : std::min(1.0, (s * s - height * height / 4) / (r * r));
    return (side * side_part + caps * cap_part) / (side + caps);
  };
  const ShapeHistogram shell(HistogramSampling::surface, HistogramPartition::shells);
  const TriangleSoup mesh = cylinder(r, height, 256, 64);
  const double outer = 0.6 * centroid_ball_diameter(mesh);
  const Eigen::VectorXd h = test::describe_frame(shell, mesh);
  for (int k = 0; k < 10; ++k) {
    INFO("shell " << k);
    const double upper = k == 9 ? 1e9 : (k + 1) * outer / 10;
    CHECK(h[k] == Approx(cdf(upper) - cdf(k * outer / 10)).margin(3e-3));
  }
}

TEST_CASE("shell histogram is invariant to rigid motion, scale and vertex order") {
  const ShapeHistogram shell(HistogramSampling::surface, HistogramPartition::shells);
  for (const auto& shape : test::test_shapes()) {
    INFO(shape.name);
    const Eigen::VectorXd base = test::describe_frame(shell, shape.mesh);
    CHECK(shell.distance(base, test::describe_frame(shell, transformed(shape.mesh, test::some_rotation(1.9),
                                                                       Eigen::Vector3d(-4, 0, 1)))) < 2e-3);
    CHECK(shell.distance(base, test::describe_frame(shell, transformed(shape.mesh, Eigen::Matrix3d::Identity(),
                                                                       Eigen::Vector3d::Zero(), 0.1))) < 2e-3);
    CHECK(shell.distance(base, test::describe_frame(shell, test::relabelled(shape.mesh))) < 5e-3);
  }
}
