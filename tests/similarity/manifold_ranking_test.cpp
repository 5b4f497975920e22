// Efficient manifold ranking (Xu et al. 2011): the Woodbury form against the direct inverse,
// symmetry and range of the dissimilarity, clusters and a manifold that Euclidean distance misses.

#include <Eigen/LU>
#include <catch2/catch.hpp>
#include <cmath>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/similarity/manifold_ranking.hpp"

using namespace seqsim;

namespace {

/// Two tight clusters of \p n points each in 3-D, far apart.
Eigen::MatrixXd clusters(int n) {
  Rng rng(3);
  Eigen::MatrixXd X(2 * n, 3);
  for (int i = 0; i < 2 * n; ++i)
    for (int j = 0; j < 3; ++j) X(i, j) = (i < n ? 0.0 : 10.0) + 0.5 * (rng.uniform() - 0.5);
  return X;
}

Eigen::MatrixXd pairwise(const Eigen::MatrixXd& X) {
  Eigen::MatrixXd D(X.rows(), X.rows());
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    for (Eigen::Index j = 0; j < X.rows(); ++j) D(i, j) = (X.row(i) - X.row(j)).norm();
  return D;
}

}  // namespace

TEST_CASE("manifold ranking separates clusters and gives a symmetric dissimilarity in [0, 1]") {
  const Eigen::MatrixXd X = clusters(20);
  ManifoldRankingOptions options;
  options.anchors = 8;
  options.nearest_anchors = 3;
  for (int from_distances = 0; from_distances < 2; ++from_distances) {
    INFO("from distances " << from_distances);
    const Eigen::MatrixXd R = from_distances ? manifold_ranking_scores_from_distances(pairwise(X), options)
                                             : manifold_ranking_scores(X, options);
    CHECK((R - R.transpose()).cwiseAbs().maxCoeff() < 1e-9);
    CHECK(R.minCoeff() >= -1e-12);
    const Eigen::MatrixXd D = ranking_dissimilarity(R);
    CHECK(D.diagonal().cwiseAbs().maxCoeff() == 0.0);
    CHECK(D.minCoeff() >= 0.0);
    CHECK(D.maxCoeff() <= 1.0);
    double within = 0.0, across = 1.0;
    for (int i = 0; i < 40; ++i)
      for (int j = 0; j < 40; ++j) {
        if (i == j) continue;
        if ((i < 20) == (j < 20)) within = std::max(within, D(i, j));
        else across = std::min(across, D(i, j));
      }
    CHECK(within < across);
    // Deterministic for a seed.
    const Eigen::MatrixXd again = from_distances ? manifold_ranking_scores_from_distances(pairwise(X), options)
                                                 : manifold_ranking_scores(X, options);
    CHECK(again == R);
  }
}

TEST_CASE("the Woodbury form equals (I - alpha S)^-1 with S from the anchor graph") {
  // With every item tied to all anchors the anchor weights are known in closed form; check the
  // ranking against a direct dense inverse built from them.
  Eigen::MatrixXd X(5, 1);
  X << 0.0, 1.0, 2.0, 3.0, 10.0;
  ManifoldRankingOptions options;
  options.anchors = 5;  // every item is an anchor (k-means on 5 points with 5 centres)
  options.nearest_anchors = 3;
  options.alpha = 0.9;
  const Eigen::MatrixXd R = manifold_ranking_scores(X, options);
  // Anchors are the points themselves; Z from the Epanechnikov kernel on the 3 nearest.
  Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(5, 5);
  for (int i = 0; i < 5; ++i) {
    std::vector<std::pair<double, int>> near;
    for (int k = 0; k < 5; ++k) near.emplace_back(std::abs(X(i, 0) - X(k, 0)), k);
    std::sort(near.begin(), near.end());
    const double h = near[2].first;
    double total = 0.0;
    for (int r = 0; r < 3; ++r) {
      const double t = near[static_cast<std::size_t>(r)].first / h;
      Z(near[static_cast<std::size_t>(r)].second, i) = std::max(0.0, 0.75 * (1.0 - t * t));
      total += Z(near[static_cast<std::size_t>(r)].second, i);
    }
    Z.col(i) /= total;
  }
  const Eigen::VectorXd lambda = Z.rowwise().sum();
  const Eigen::MatrixXd W = Z.transpose() * lambda.cwiseInverse().asDiagonal() * Z;
  const Eigen::VectorXd degree = W.rowwise().sum();
  const Eigen::MatrixXd S = degree.cwiseSqrt().cwiseInverse().asDiagonal() * W * degree.cwiseSqrt().cwiseInverse().asDiagonal();
  const Eigen::MatrixXd direct = (Eigen::MatrixXd::Identity(5, 5) - 0.9 * S).inverse();
  CHECK((R - direct).cwiseAbs().maxCoeff() < 1e-9 * direct.cwiseAbs().maxCoeff());
}

TEST_CASE("ranking follows a manifold: the ends of a nearly closed ring are far along it") {
  // 120 points on a unit circle with a gap of 0.25 rad: the two ends are Euclidean neighbours
  // (0.25 apart), point 10 is 0.5 away in space and along the ring.
  const int n = 120;
  const double arc = 2.0 * M_PI - 0.25;
  Eigen::MatrixXd X(n, 2);
  for (int i = 0; i < n; ++i) X.row(i) << std::cos(arc * i / (n - 1)), std::sin(arc * i / (n - 1));
  ManifoldRankingOptions options;
  options.anchors = 60;
  options.nearest_anchors = 3;
  const Eigen::MatrixXd D = ranking_dissimilarity(manifold_ranking_scores(X, options));
  const Eigen::MatrixXd E = pairwise(X);
  CHECK(E(0, n - 1) < 0.6 * E(0, 10));
  CHECK(D(0, 10) < D(0, n - 1));
  CHECK(D(0, 1) < D(0, 10));
}

TEST_CASE("manifold ranking rejects bad input") {
  CHECK_THROWS_AS(manifold_ranking_scores(Eigen::MatrixXd::Zero(1, 3)), NumericalError);
  ManifoldRankingOptions options;
  options.alpha = 1.0;
  CHECK_THROWS_AS(manifold_ranking_scores(Eigen::MatrixXd::Random(5, 2), options), NumericalError);
  Eigen::MatrixXd bad = Eigen::MatrixXd::Zero(3, 3);
  bad(0, 1) = -1.0;
  CHECK_THROWS_AS(manifold_ranking_scores_from_distances(bad), NumericalError);
}
