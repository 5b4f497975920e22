#include "seqsim/evaluation/groundtruth.hpp"

#include <tbb/task_arena.h>

#include <catch2/catch.hpp>
#include <stdexcept>
#include <cmath>

#include "seqsim/core/error.hpp"
#include "seqsim/evaluation/hausdorff.hpp"
#include "seqsim/evaluation/rigid_registration.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "test_support.hpp"

using namespace seqsim;

namespace {
/// Frame k of a made-up animation: the sphere stretched along y and bent by a k-dependent
/// amount, then moved rigidly (which the ground truth must ignore).
Vertices animated_frame(const Vertices& rest, int k) {
  Vertices V = rest;
  const double stretch = 1.0 + 0.05 * k, bend = 0.04 * (k % 4);
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    V(i, 1) *= stretch;
    V(i, 0) += bend * V(i, 1) * V(i, 1);
  }
  const RigidTransform motion{test::some_rotation(0.3 * k), Eigen::Vector3d(k, -0.5 * k, 2.0)};
  for (Eigen::Index i = 0; i < V.rows(); ++i) V.row(i) = motion.apply(V.row(i).transpose()).transpose();
  return V;
}
}  // namespace

TEST_CASE("registered Hausdorff matrix matches registration plus brute force per pair") {
  const Vertices rest = icosphere(2, 1.0).V;
  std::vector<Vertices> frames;
  for (int k = 0; k < 6; ++k) frames.push_back(animated_frame(rest, k));
  const Eigen::MatrixXd D = registered_hausdorff_matrix(frames);
  REQUIRE(D.rows() == 6);
  for (int i = 0; i < 6; ++i) {
    CHECK(D(i, i) == 0.0);
    for (int j = i + 1; j < 6; ++j) {
      const RigidTransform fit = kabsch(frames[i], frames[j]);
      Vertices moved(frames[i].rows(), 3);
      for (Eigen::Index v = 0; v < moved.rows(); ++v)
        moved.row(v) = fit.apply(frames[i].row(v).transpose()).transpose();
      INFO("pair " << i << ", " << j);
      CHECK(D(i, j) == D(j, i));
      CHECK(D(i, j) == Approx(hausdorff_distance_brute_force(moved, frames[j])).epsilon(1e-9));
    }
  }
  // Frames 0 and 4 differ by stretch only (bend 0 for both), more than frames 0 and 1.
  CHECK(D(0, 4) > D(0, 1));
}

TEST_CASE("registered Hausdorff matrix ignores rigid motion") {
  const Vertices rest = torus(1.0, 0.3, 48, 24).V;
  std::vector<Vertices> frames;
  for (int k = 0; k < 4; ++k) {
    const RigidTransform motion{test::some_rotation(0.9 * k), Eigen::Vector3d(3.0 * k, 1.0, -k)};
    Vertices V(rest.rows(), 3);
    for (Eigen::Index i = 0; i < V.rows(); ++i) V.row(i) = motion.apply(rest.row(i).transpose()).transpose();
    frames.push_back(V);
  }
  CHECK(registered_hausdorff_matrix(frames).maxCoeff() < 1e-12);
}

TEST_CASE("registered Hausdorff matrix does not depend on the thread count") {
  const Vertices rest = icosphere(3, 1.0).V;
  std::vector<Vertices> frames;
  for (int k = 0; k < 8; ++k) frames.push_back(animated_frame(rest, k));
  Eigen::MatrixXd one, many;
  tbb::task_arena(1).execute([&] { one = registered_hausdorff_matrix(frames); });
  tbb::task_arena(4).execute([&] { many = registered_hausdorff_matrix(frames); });
  CHECK(one == many);
}

TEST_CASE("require_shared_topology names the frames that differ") {
  const TriangleSoup sphere = icosphere(2, 1.0);
  const std::vector<std::string> labels{"a.obj", "b.obj", "c.obj"};
  CHECK_NOTHROW(require_shared_topology({sphere, sphere, sphere}, labels));

  const TriangleSoup other = icosphere(1, 1.0);
  try {
    require_shared_topology({sphere, sphere, other}, labels);
    FAIL("no error for a different vertex count");
  } catch (const InputError& error) {
    const std::string message = error.what();
    CHECK(message.find("frame 2 (c.obj)") != std::string::npos);
    CHECK(message.find("frame 0 (a.obj)") != std::string::npos);
    CHECK(message.find("has 42 vertices") != std::string::npos);
    CHECK(error.path() == "c.obj");
  }

  TriangleSoup reversed = sphere;
  reversed.F.col(0).swap(reversed.F.col(1));
  CHECK_THROWS_AS(require_shared_topology({sphere, reversed}, {"a.obj", "b.obj"}), InputError);

  // A face dropped by the reader in one pose only is not a different mesh.
  TriangleSoup dropped = sphere;
  dropped.F = Faces(sphere.F.rows() - 1, 3);
  dropped.F << sphere.F.topRows(10), sphere.F.bottomRows(sphere.F.rows() - 11);
  CHECK_NOTHROW(require_shared_topology({sphere, dropped}, {"a.obj", "b.obj"}));
  CHECK_NOTHROW(require_shared_topology({dropped, sphere}, {"a.obj", "b.obj"}));
}

TEST_CASE("height, axes and the truly-similar threshold") {
  const TriangleSoup slab = box(Eigen::Vector3d(2.0, 0.6, 0.3), 2);
  CHECK(height_along(slab.V, Axis::X) == Approx(2.0));
  CHECK(height_along(slab.V, Axis::Y) == Approx(0.6));
  CHECK(height_along(slab.V, Axis::Z) == Approx(0.3));
  CHECK(parse_axis("Z") == Axis::Z);
  CHECK(axis_name(parse_axis("y")) == "y");
  CHECK_THROWS_AS(parse_axis("up"), OptionError);
  CHECK(default_similarity_ratio == Approx(10.0 / 170.0));

  Eigen::MatrixXd D(2, 2);
  D << 0.0, 0.1, 0.1, 0.0;
  CHECK(truly_similar(D, 0.1)(0, 1) == false);  // "falls below": strict
  CHECK(truly_similar(D, 0.10001)(0, 1) == true);
}

TEST_CASE("registered Hausdorff distances of chosen pairs are the matrix entries") {
  const Vertices rest = icosphere(2, 1.0).V;
  std::vector<Vertices> frames;
  for (int k = 0; k < 5; ++k) frames.push_back(animated_frame(rest, k));
  const Eigen::MatrixXd D = registered_hausdorff_matrix(frames);
  const std::vector<std::pair<std::size_t, std::size_t>> pairs = {{0, 3}, {4, 1}, {2, 2}, {1, 2}};
  const std::vector<double> values = registered_hausdorff_pairs(frames, pairs);
  REQUIRE(values.size() == 4);
  CHECK(values[0] == D(0, 3));
  CHECK(values[1] == Approx(D(1, 4)).epsilon(1e-12));  // the other direction of registration
  CHECK(values[2] == 0.0);
  CHECK(values[3] == D(1, 2));
  CHECK_THROWS_AS(registered_hausdorff_pairs(frames, {{0, 5}}), std::out_of_range);
}
