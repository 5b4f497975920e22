#include <catch2/catch.hpp>
#include <cmath>

#include "descriptor_checks.hpp"
#include "seqsim/descriptors/registry.hpp"
#include "seqsim/descriptors/spin_image.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "test_support.hpp"
#include "volume_test_shapes.hpp"

using namespace seqsim;

namespace {

Eigen::VectorXd in_run(const Descriptor& descriptor, const TriangleSoup& mesh, const TriangleSoup& first) {
  const FrameContext frame(mesh, 0, 7, RunContext::from_first_frame(first));
  return descriptor.compute(frame);
}

TriangleSoup mirrored(const TriangleSoup& mesh) {
  return transformed(mesh, Eigen::Vector3d(-1.0, 1.0, 1.0).asDiagonal(), Eigen::Vector3d::Zero());
}

}  // namespace

TEST_CASE("spin image of a sphere: Archimedes' uniform height distribution along any axis") {
  // Area of a sphere is uniform in the height alpha along any axis (Archimedes), so with support
  // 1.2 R each alpha row of width 2.4 R / 40 inside [-R, R] holds 0.06 / 2 of the area, and beta
  // is sqrt(R^2 - alpha^2).
  SpinImageParameters params;
  params.samples = 400'000;
  const SpinImage spin(params);
  const Eigen::VectorXd h = test::describe_frame(spin, icosphere(5, 1.0));
  REQUIRE(h.size() == 1600);
  CHECK(h.sum() == Approx(1.0));
  for (int row = 0; row < 40; ++row) {
    const double lo = -1.2 + row * 0.06, hi = lo + 0.06;
    const double expected = std::max(0.0, std::min(hi, 1.0) - std::max(lo, -1.0)) / 2.0;
    INFO("row " << row);
    CHECK(h.segment(row * 40, 40).sum() == Approx(expected).margin(2e-3));
  }
  // Mass at beta near R only around the equator: row 20 (alpha in [0, 0.06 R]) has beta in [0.998 R, R].
  CHECK(h[20 * 40 + 33] > 0.9 * h.segment(20 * 40, 40).sum());
}

TEST_CASE("spin image cannot tell a shape from its mirror image, the rotation-searched histogram can") {
  // Temporal-sequence paper 5.2: the reflective ambiguity of the spin image.
  const TriangleSoup shape = test::tripod_in_general_position();
  const TriangleSoup mirror = mirrored(shape);
  const TriangleSoup turned = transformed(shape, test::rotation_about(1, 63.0), Eigen::Vector3d::Zero());
  SpinImageParameters params;
  params.samples = 200'000;
  const SpinImage spin(params);
  const Eigen::VectorXd s = in_run(spin, shape, shape);
  const double spin_mirror = spin.distance(s, in_run(spin, mirror, shape));
  const double spin_other = spin.distance(s, in_run(spin, test::tripod_in_general_position(1.2), shape));
  INFO("spin image: mirror " << spin_mirror << ", other shape " << spin_other);
  CHECK(spin_mirror < 1e-9);
  CHECK(spin_other > 0.01);
  CHECK(spin.distance(s, in_run(spin, turned, shape)) < 1e-9);

  for (const std::string name : {"surface-spherical-rotation", "volume-spherical-rotation"}) {
    INFO(name);
    auto histogram = make_descriptor(name);
    if (name.rfind("surface", 0) == 0) histogram->set_parameter("samples", "200000");
    const Eigen::VectorXd h = in_run(*histogram, shape, shape);
    const double to_mirror = histogram->distance(h, in_run(*histogram, mirror, shape));
    const double to_turned = histogram->distance(h, in_run(*histogram, turned, shape));
    INFO("mirror " << to_mirror << ", rotated copy " << to_turned);
    CHECK(to_mirror > 10.0 * to_turned);
    CHECK(to_mirror > 0.02);
  }
}

TEST_CASE("spin image is unchanged by rigid motion") {
  SpinImageParameters params;
  params.samples = 200'000;
  const SpinImage spin(params);
  const TriangleSoup shape = test::tripod_in_general_position();
  const Eigen::VectorXd s = in_run(spin, shape, shape);
  // The moved copy draws the moved samples, except where the face areas' last bits (which differ
  // with the instruction set: FMA or not) tip a step of the alias table's construction and a few
  // faces trade samples: measured 6e-5 with AVX-512, well below the distance between two
  // independent samples (checked here).
  const FrameContext other_seed(shape, 0, 8, RunContext::from_first_frame(shape));
  CHECK(spin.distance(s, spin.compute(other_seed)) > 2e-3);
  CHECK(spin.distance(s, in_run(spin, transformed(shape, test::some_rotation(2.3), Eigen::Vector3d(4, -1, 2)), shape)) <
        1e-3);
}
