#pragma once
/// \file
/// Efficient Manifold Ranking (EMR): Xu, Bu, Chen, Cai, He, Liu, Luo, "Efficient manifold
/// ranking for image retrieval", SIGIR 2011 -- the dissimilarity the KLBO-IWKS paper computes
/// over all shapes at the end (its section 4.1 and table 5). A post-process over all frames of a
/// run: it needs every frame, so it runs after the stream, on the feature table or on a distance
/// matrix.
///
/// The anchor graph: d anchors (k-means centres of the features, or frames chosen by seeded
/// k-medoids++ when only distances are given); each item is tied to its s nearest anchors with
/// Nadaraya-Watson weights of the Epanechnikov kernel, bandwidth its distance to the s-th
/// nearest anchor (Xu et al. eq. 8, 9), Z (d x n) with columns summing to 1. Affinity
/// W = Z^T Lambda^-1 Z (Lambda = diag(Z 1)), D = diag(W 1), S = D^-1/2 W D^-1/2 = H^T H with
/// H = Lambda^-1/2 Z D^-1/2, and the ranking of all queries at once
/// R = (I - alpha S)^-1 = I + H^T (I / alpha - H H^T)^-1 H (Woodbury; a d x d solve).

#include <Eigen/Core>
#include <cstdint>

namespace seqsim {

struct ManifoldRankingOptions {
  /// d anchors (KLBO paper: 100, 220, 500, 70 by benchmark; Xu et al.: 1000 for 1M images);
  /// clamped to the number of items.
  int anchors = 100;
  /// s nearest anchors per item (Xu et al.: 5).
  int nearest_anchors = 5;
  /// Ranking propagation alpha in (0, 1) (Xu et al., Zhou et al. 2004: 0.99).
  double alpha = 0.99;
  /// k-means iterations for anchors from features (Xu et al.: 5, "k-means need not converge").
  int kmeans_iterations = 5;
  /// Seed of the anchor selection: same input and seed, same ranking.
  std::uint64_t seed = 1;
};

/// n x n ranking scores R from the rows of \p features (n x D), anchors by k-means.
/// R is symmetric; column j ranks every item for query j (larger = more relevant).
/// \throw NumericalError for fewer than two items or non-finite features.
Eigen::MatrixXd manifold_ranking_scores(const Eigen::MatrixXd& features, const ManifoldRankingOptions& options = {});

/// n x n ranking scores from a symmetric distance matrix (n x n, zero diagonal): anchors are
/// items chosen by seeded k-medoids++ and distances to them are read from the matrix.
Eigen::MatrixXd manifold_ranking_scores_from_distances(const Eigen::MatrixXd& distances,
                                                       const ManifoldRankingOptions& options = {});

/// A symmetric dissimilarity from ranking scores: 1 - R_ij / sqrt(R_ii R_jj), in [0, 1] for
/// these R (all entries non-negative), 0 on the diagonal; comparable across queries, so that
/// one threshold over all pairs (ROC) is meaningful.
Eigen::MatrixXd ranking_dissimilarity(const Eigen::MatrixXd& scores);

}  // namespace seqsim
