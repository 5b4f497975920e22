#pragma once
/// \file
/// ROC analysis of a distance matrix against ground-truth similarity (Huang et al., "Shape
/// similarity for 3D video sequences of people", section 4.2).
///
/// A pair is predicted similar when its distance is at or below the threshold tau; sweeping
/// tau over the distinct distances gives the curve. With the paper's confusion matrix (ts true
/// similar, fs false similar, fd false dissimilar, td true dissimilar):
/// TPR = ts / (ts + fd), FPR = fs / (fs + td). Pairs with equal distances are classified
/// together, so a tie is one step of the curve (a diagonal segment when it mixes both kinds).

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "seqsim/evaluation/groundtruth.hpp"

namespace seqsim {

/// Distances of frame pairs with their ground truth; lower distance = predicted more similar.
struct LabelledPairs {
  std::vector<double> distances;
  std::vector<char> truly_similar;  ///< 1 or 0 per pair
  std::size_t missing = 0;          ///< pairs left out: their distance is NaN
};

/// The pairs (rows[a], rows[b]) for a < b of two N x N matrices (the upper triangle of the
/// submatrix on \p rows; all rows when \p rows is empty).
/// A NaN distance (a descriptor could not describe one of the frames) leaves the pair out,
/// counted in LabelledPairs::missing. \throw NumericalError when the shapes differ.
LabelledPairs upper_triangle_pairs(const Eigen::MatrixXd& distances, const SimilarityMask& truly_similar,
                                   const std::vector<Eigen::Index>& rows = {});

/// One threshold of the sweep: pairs with distance <= threshold are predicted similar.
struct RocPoint {
  double threshold = -std::numeric_limits<double>::infinity();  ///< -inf: nothing predicted similar
  std::size_t true_similar = 0;                                 ///< ts
  std::size_t false_similar = 0;                                ///< fs
  double tpr = 0.0;
  double fpr = 0.0;
};

/// Points from (0, 0) at threshold -inf to (1, 1), one per distinct distance, FPR and TPR
/// non-decreasing.
struct RocCurve {
  std::vector<RocPoint> points;
  std::size_t positives = 0;  ///< truly similar pairs, ts + fd
  std::size_t negatives = 0;  ///< truly dissimilar pairs, fs + td
};

/// \throw NumericalError when there is no truly similar or no truly dissimilar pair (the
/// rates are undefined) or the two vectors differ in size.
RocCurve roc_curve(const LabelledPairs& pairs);

/// Area under the curve with ties as diagonal segments, which equals the probability that a
/// random truly similar pair has a smaller distance than a random dissimilar one, ties
/// counting 1/2 (Mann-Whitney U / (P N)).
double area_under_curve(const RocCurve& curve);

/// Average precision: the mean over truly similar pairs, ranked by distance, of the precision
/// at that pair; tied pairs share the precision of their whole group (as thresholding at the
/// group's distance gives), i.e. sum over thresholds of (recall step) x precision.
double average_precision(const RocCurve& curve);

/// The highest TPR of a threshold whose FPR does not exceed \p max_fpr (an operating point
/// reachable without randomising between tied pairs).
double tpr_at_fpr(const RocCurve& curve, double max_fpr);

/// The rate at which FPR equals the false-negative rate 1 - TPR, on the piecewise-linear curve.
double equal_error_rate(const RocCurve& curve);

/// The summary numbers of one curve.
struct RocSummary {
  std::size_t pairs = 0;
  std::size_t truly_similar = 0;
  double auc = 0.0;
  double average_precision = 0.0;
  double tpr_at_fpr_5 = 0.0;   ///< TPR at FPR <= 5%
  double tpr_at_fpr_10 = 0.0;  ///< TPR at FPR <= 10%
  double equal_error_rate = 0.0;
};

RocSummary summarize(const RocCurve& curve);

/// How far an AUC and an average precision measured on a uniform sample of pairs may be from
/// their values over all pairs: percentile bootstrap intervals (the pairs resampled with
/// replacement, AUC and AP recomputed each time, ties as in area_under_curve and
/// average_precision).
struct RocConfidence {
  double level = 0.95;
  int resamples = 0;  ///< resamples that had similar and dissimilar pairs (the others are skipped)
  double auc_low = 0.0, auc_high = 0.0;
  double average_precision_low = 0.0, average_precision_high = 0.0;
};

/// \p resamples >= 1 draws from Rng(\p seed); \p level in (0, 1).
/// \throw NumericalError as roc_curve when the pairs lack similar or dissimilar ones.
RocConfidence bootstrap_confidence(const LabelledPairs& pairs, int resamples, std::uint64_t seed, double level = 0.95);

}  // namespace seqsim
