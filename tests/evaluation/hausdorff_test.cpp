#include "seqsim/evaluation/hausdorff.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "seqsim/core/error.hpp"
#include "test_support.hpp"

using namespace seqsim;

namespace {
Vertices points(std::initializer_list<Eigen::RowVector3d> rows) {
  Vertices V(static_cast<Eigen::Index>(rows.size()), 3);
  Eigen::Index i = 0;
  for (const auto& row : rows) V.row(i++) = row;
  return V;
}

Vertices random_points(std::mt19937& rng, Eigen::Index n, double spread) {
  std::uniform_real_distribution<double> u(-spread, spread);
  Vertices V(n, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) V(i, k) = u(rng);
  return V;
}
}  // namespace

TEST_CASE("Hausdorff distance of hand-computed point sets") {
  // X on the x axis at 0, 1, 2; Y at 0 and at (0, 3, 0). Nearest of X in Y: 0, 1, 2 -> 2.
  // Nearest of Y in X: 0 and |(0,3,0) - (0,0,0)| = 3 -> 3. D_H = max = 3.
  const Vertices X = points({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}});
  const Vertices Y = points({{0, 0, 0}, {0, 3, 0}});
  CHECK(hausdorff_distance(X, Y) == Approx(3.0));
  CHECK(hausdorff_distance(Y, X) == Approx(3.0));
  CHECK(hausdorff_distance_brute_force(X, Y) == Approx(3.0));
  // Moving the far point of Y to (2, 0, 0.5): the X->Y side dominates with 1 (point 1 of X).
  const Vertices Z = points({{0, 0, 0}, {2, 0, 0.5}});
  CHECK(hausdorff_distance(X, Z) == Approx(1.0));
  CHECK(hausdorff_distance(X, X) == 0.0);
}

TEST_CASE("Hausdorff distance with KD-trees equals brute force on random sets") {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 20; ++trial) {
    const Vertices X = random_points(rng, 50 + 37 * trial, 1.0);
    const Vertices Y = random_points(rng, 400 - 13 * trial, 1.0 + 0.1 * trial);
    INFO("trial " << trial);
    // The same squared distances in the same order: equal, not just close.
    CHECK(hausdorff_distance(X, Y) == hausdorff_distance_brute_force(X, Y));
  }
}

TEST_CASE("corresponding Hausdorff distance equals brute force on the moved set") {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const Vertices X = random_points(rng, 300, 1.0);
    // Y = X moved rigidly plus per-point noise, some points far off: the bound must not hide them.
    const RigidTransform T{test::some_rotation(0.3 * trial), Eigen::Vector3d(0.1 * trial, 2.0, -1.0)};
    Vertices Y(X.rows(), 3);
    std::normal_distribution<double> noise(0.0, trial % 2 ? 0.01 : 0.2);
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
      Y.row(i) = T.apply(X.row(i).transpose()).transpose();
      for (int k = 0; k < 3; ++k) Y(i, k) += noise(rng);
    }
    Y.row(17) += Eigen::RowVector3d(0.0, 0.0, 1.5);
    const RigidTransform fit = kabsch(X, Y);
    Vertices X_moved(X.rows(), 3);
    for (Eigen::Index i = 0; i < X.rows(); ++i) X_moved.row(i) = fit.apply(X.row(i).transpose()).transpose();
    INFO("trial " << trial);
    const double fast = corresponding_hausdorff_distance(X, Y, fit);
    // Only rounding differs: one direction is measured in X's coordinates.
    CHECK(fast == Approx(hausdorff_distance_brute_force(X_moved, Y)).epsilon(1e-12));
  }
}

TEST_CASE("PointCloudIndex finds the nearest point") {
  std::mt19937 rng(9);
  const Vertices X = random_points(rng, 1000, 1.0);
  const PointCloudIndex index(X);
  for (int q = 0; q < 50; ++q) {
    const Eigen::Vector3d query = random_points(rng, 1, 1.5).row(0).transpose();
    const double nearest = (X.rowwise() - query.transpose()).rowwise().squaredNorm().minCoeff();
    CHECK(index.nearest_squared_distance(query) == Approx(nearest).epsilon(1e-14));
  }
}

TEST_CASE("Hausdorff distance rejects empty or mismatched sets") {
  const Vertices X = Vertices::Zero(3, 3);
  CHECK_THROWS_AS(hausdorff_distance(X, Vertices(0, 3)), NumericalError);
  CHECK_THROWS_AS(corresponding_hausdorff_distance(X, Vertices::Zero(4, 3), RigidTransform{}), NumericalError);
  CHECK_THROWS_AS(CorrespondingPointSets({}), NumericalError);
}
