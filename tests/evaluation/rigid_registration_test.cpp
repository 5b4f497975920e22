#include "seqsim/evaluation/rigid_registration.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <catch2/catch.hpp>
#include <random>

#include "seqsim/core/error.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "test_support.hpp"

using namespace seqsim;

namespace {
Vertices moved(const Vertices& V, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  return ((V * R.transpose()).rowwise() + t.transpose()).eval();
}
}  // namespace

TEST_CASE("kabsch recovers a known rotation and translation") {
  for (const auto& shape : test::test_shapes()) {
    INFO(shape.name);
    const Eigen::Matrix3d R = test::some_rotation(1.9);
    const Eigen::Vector3d t(0.3, -2.0, 5.5);
    const RigidTransform found = kabsch(shape.mesh.V, moved(shape.mesh.V, R, t));
    CHECK((found.rotation - R).norm() < 1e-10);
    CHECK((found.translation - t).norm() < 1e-10);
  }
}

TEST_CASE("kabsch fits noisy correspondences in the least-squares sense") {
  const Vertices V = icosphere(2, 1.0).V;
  const Eigen::Matrix3d R = test::some_rotation(0.4);
  Vertices target = moved(V, R, Eigen::Vector3d(1, 2, 3));
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (Eigen::Index i = 0; i < target.rows(); ++i)
    for (int k = 0; k < 3; ++k) target(i, k) += noise(rng);
  const RigidTransform fit = kabsch(V, target);
  const auto residual = [&](const RigidTransform& T) {
    double sum = 0.0;
    for (Eigen::Index i = 0; i < V.rows(); ++i)
      sum += (T.apply(V.row(i).transpose()) - target.row(i).transpose()).squaredNorm();
    return sum;
  };
  CHECK((fit.rotation - R).norm() < 0.01);
  // Any perturbation of the optimum fits worse.
  RigidTransform nudged = fit;
  nudged.rotation = Eigen::AngleAxisd(1e-3, Eigen::Vector3d::UnitZ()).toRotationMatrix() * fit.rotation;
  CHECK(residual(fit) < residual(nudged));
  nudged = fit;
  nudged.translation.x() += 1e-3;
  CHECK(residual(fit) < residual(nudged));
}

TEST_CASE("kabsch returns a proper rotation for a mirrored target") {
  const Vertices V = test::test_shapes()[4].mesh.V;  // the elongated box: no symmetry makes R unique by chance
  Vertices mirrored = V;
  mirrored.col(0) *= -1.0;
  const RigidTransform fit = kabsch(V, moved(mirrored, test::some_rotation(0.8), Eigen::Vector3d(0, 1, 0)));
  CHECK(fit.rotation.determinant() == Approx(1.0).margin(1e-12));
  CHECK((fit.rotation.transpose() * fit.rotation - Eigen::Matrix3d::Identity()).norm() < 1e-12);
}

TEST_CASE("nearest_rotation replaces the best reflection by the best rotation") {
  // H = diag(3, 2, -1): the best orthogonal matrix is the reflection diag(1, 1, -1) with
  // trace(R H) = 6; over rotations the maximum is R = I with 4 (diag(1, -1, -1) gives 2).
  const Eigen::Matrix3d H = Eigen::Vector3d(3.0, 2.0, -1.0).asDiagonal();
  const Eigen::Matrix3d R = nearest_rotation(H);
  CHECK((R - Eigen::Matrix3d::Identity()).norm() < 1e-12);
}

TEST_CASE("kabsch rejects empty or mismatched sets") {
  CHECK_THROWS_AS(kabsch(Vertices(0, 3), Vertices(0, 3)), NumericalError);
  CHECK_THROWS_AS(kabsch(Vertices::Zero(4, 3), Vertices::Zero(5, 3)), NumericalError);
}

TEST_CASE("RigidTransform inverse undoes the transform") {
  const RigidTransform T{test::some_rotation(2.2), Eigen::Vector3d(4, -1, 2)};
  const Eigen::Vector3d p(0.5, 0.25, -3);
  CHECK((T.inverse().apply(T.apply(p)) - p).norm() < 1e-12);
}
