#include "seqsim/similarity/manifold_ranking.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"

namespace seqsim {
namespace {

void check(const ManifoldRankingOptions& options, Eigen::Index n) {
  if (n < 2) throw NumericalError("manifold ranking: needs at least two items");
  if (options.anchors < 1) throw NumericalError("manifold ranking: anchors must be at least 1");
  if (options.nearest_anchors < 1) throw NumericalError("manifold ranking: nearest_anchors must be at least 1");
  if (!(options.alpha > 0.0 && options.alpha < 1.0)) throw NumericalError("manifold ranking: alpha must be in (0, 1)");
}

/// Index drawn with probability proportional to \p mass (uniform when it is all zero).
Eigen::Index draw(Rng& rng, const Eigen::VectorXd& mass) {
  const double total = mass.sum();
  const Eigen::Index n = mass.size();
  if (!(total > 0.0)) return static_cast<Eigen::Index>(rng.next() % static_cast<std::uint64_t>(n));
  double u = rng.uniform() * total;
  for (Eigen::Index i = 0; i < n; ++i) {
    u -= mass[i];
    if (u < 0.0) return i;
  }
  for (Eigen::Index i = n - 1; i > 0; --i)
    if (mass[i] > 0.0) return i;
  return 0;
}

/// Z (d x n): each item's Nadaraya-Watson weights on its s nearest anchors, Epanechnikov kernel
/// with the item's distance to its s-th nearest anchor as bandwidth (Xu et al. 2011, eq. 8, 9).
/// \param distance n x d item-to-anchor distances.
Eigen::MatrixXd anchor_weights(const Eigen::MatrixXd& distance, int nearest) {
  const Eigen::Index n = distance.rows(), d = distance.cols();
  const auto s = static_cast<Eigen::Index>(std::min<Eigen::Index>(nearest, d));
  Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(d, n);
  std::vector<Eigen::Index> order(static_cast<std::size_t>(d));
  for (Eigen::Index i = 0; i < n; ++i) {
    std::iota(order.begin(), order.end(), Eigen::Index{0});
    std::partial_sort(order.begin(), order.begin() + s, order.end(), [&](Eigen::Index a, Eigen::Index b) {
      return distance(i, a) < distance(i, b) || (distance(i, a) == distance(i, b) && a < b);
    });
    const double bandwidth = distance(i, order[static_cast<std::size_t>(s - 1)]);
    double total = 0.0;
    for (Eigen::Index r = 0; r < s; ++r) {
      const Eigen::Index k = order[static_cast<std::size_t>(r)];
      const double t = bandwidth > 0.0 ? distance(i, k) / bandwidth : 0.0;
      const double w = bandwidth > 0.0 ? std::max(0.0, 0.75 * (1.0 - t * t)) : 1.0;
      Z(k, i) = w;
      total += w;
    }
    if (!(total > 0.0)) {  // s = 1, or every nearest anchor at the bandwidth: the nearest takes it all
      Z.col(i).setZero();
      Z(order.front(), i) = 1.0;
      total = 1.0;
    }
    Z.col(i) /= total;
  }
  return Z;
}

/// R = (I - alpha S)^-1 through the anchor graph (see the header).
Eigen::MatrixXd ranking_from_anchor_weights(const Eigen::MatrixXd& Z, double alpha) {
  const Eigen::VectorXd lambda = Z.rowwise().sum();  // d
  Eigen::MatrixXd scaled = Z;
  for (Eigen::Index k = 0; k < Z.rows(); ++k) scaled.row(k) *= lambda[k] > 0.0 ? 1.0 / std::sqrt(lambda[k]) : 0.0;
  // W = scaled^T scaled; D = diag(W 1).
  const Eigen::VectorXd degree = scaled.transpose() * (scaled * Eigen::VectorXd::Ones(Z.cols()));
  Eigen::MatrixXd H = scaled;
  for (Eigen::Index i = 0; i < Z.cols(); ++i) H.col(i) *= degree[i] > 0.0 ? 1.0 / std::sqrt(degree[i]) : 0.0;
  Eigen::MatrixXd inner = -H * H.transpose();
  inner.diagonal().array() += 1.0 / alpha;
  const Eigen::LLT<Eigen::MatrixXd> solver(inner);
  if (solver.info() != Eigen::Success) throw NumericalError("manifold ranking: the anchor system is not positive definite");
  Eigen::MatrixXd R = H.transpose() * solver.solve(H);
  R.diagonal().array() += 1.0;
  return 0.5 * (R + R.transpose());
}

}  // namespace

Eigen::MatrixXd manifold_ranking_scores(const Eigen::MatrixXd& features, const ManifoldRankingOptions& options) {
  const Eigen::Index n = features.rows();
  check(options, n);
  if (!features.allFinite()) throw NumericalError("manifold ranking: non-finite features");
  const Eigen::Index d = std::min<Eigen::Index>(options.anchors, n);
  // Anchors: seeded k-means++ then Lloyd iterations (Xu et al. 2011, 3.2).
  Rng rng(derive_seed(options.seed, 0, hash_name("emr-kmeans")));
  Eigen::MatrixXd centres(d, features.cols());
  Eigen::VectorXd nearest = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  centres.row(0) = features.row(draw(rng, Eigen::VectorXd::Ones(n)));
  for (Eigen::Index c = 0;; ++c) {
    nearest = nearest.cwiseMin((features.rowwise() - centres.row(c)).rowwise().squaredNorm());
    if (c + 1 == d) break;
    centres.row(c + 1) = features.row(draw(rng, nearest));
  }
  for (int iteration = 0; iteration < options.kmeans_iterations; ++iteration) {
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(d, features.cols());
    Eigen::VectorXd count = Eigen::VectorXd::Zero(d);
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::Index best;
      (centres.rowwise() - features.row(i)).rowwise().squaredNorm().minCoeff(&best);
      sums.row(best) += features.row(i);
      count[best] += 1.0;
    }
    for (Eigen::Index c = 0; c < d; ++c)
      if (count[c] > 0.0) centres.row(c) = sums.row(c) / count[c];
  }
  Eigen::MatrixXd distance(n, d);
  for (Eigen::Index c = 0; c < d; ++c) distance.col(c) = (features.rowwise() - centres.row(c)).rowwise().norm();
  return ranking_from_anchor_weights(anchor_weights(distance, options.nearest_anchors), options.alpha);
}

Eigen::MatrixXd manifold_ranking_scores_from_distances(const Eigen::MatrixXd& distances,
                                                       const ManifoldRankingOptions& options) {
  const Eigen::Index n = distances.rows();
  check(options, n);
  if (distances.cols() != n || !distances.allFinite() || distances.minCoeff() < 0.0)
    throw NumericalError("manifold ranking: expected a square matrix of finite non-negative distances");
  const Eigen::Index d = std::min<Eigen::Index>(options.anchors, n);
  // k-medoids++ seeding, then alternating assignment and medoid update.
  Rng rng(derive_seed(options.seed, 0, hash_name("emr-kmedoids")));
  std::vector<Eigen::Index> medoids = {draw(rng, Eigen::VectorXd::Ones(n))};
  Eigen::VectorXd nearest = distances.col(medoids.front()).cwiseAbs2();
  while (static_cast<Eigen::Index>(medoids.size()) < d) {
    medoids.push_back(draw(rng, nearest));
    nearest = nearest.cwiseMin(distances.col(medoids.back()).cwiseAbs2());
  }
  for (int iteration = 0; iteration < options.kmeans_iterations; ++iteration) {
    std::vector<std::vector<Eigen::Index>> members(static_cast<std::size_t>(d));
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::Index best = 0;
      for (Eigen::Index c = 1; c < d; ++c)
        if (distances(i, medoids[static_cast<std::size_t>(c)]) < distances(i, medoids[static_cast<std::size_t>(best)])) best = c;
      members[static_cast<std::size_t>(best)].push_back(i);
    }
    for (Eigen::Index c = 0; c < d; ++c) {
      const auto& group = members[static_cast<std::size_t>(c)];
      double best_cost = std::numeric_limits<double>::infinity();
      for (Eigen::Index candidate : group) {
        double cost = 0.0;
        for (Eigen::Index j : group) cost += distances(candidate, j);
        if (cost < best_cost) {
          best_cost = cost;
          medoids[static_cast<std::size_t>(c)] = candidate;
        }
      }
    }
  }
  Eigen::MatrixXd distance(n, d);
  for (Eigen::Index c = 0; c < d; ++c) distance.col(c) = distances.col(medoids[static_cast<std::size_t>(c)]);
  return ranking_from_anchor_weights(anchor_weights(distance, options.nearest_anchors), options.alpha);
}

Eigen::MatrixXd ranking_dissimilarity(const Eigen::MatrixXd& scores) {
  const Eigen::Index n = scores.rows();
  if (scores.cols() != n) throw NumericalError("manifold ranking: the score matrix is not square");
  const Eigen::VectorXd scale = scores.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  Eigen::MatrixXd out = (Eigen::MatrixXd::Ones(n, n) - scale.asDiagonal() * scores * scale.asDiagonal()).cwiseMax(0.0);
  out.diagonal().setZero();
  return 0.5 * (out + out.transpose());
}

}  // namespace seqsim
