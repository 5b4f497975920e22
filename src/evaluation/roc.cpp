#include "seqsim/evaluation/roc.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"

namespace seqsim {

LabelledPairs upper_triangle_pairs(const Eigen::MatrixXd& distances, const SimilarityMask& truly_similar,
                                   const std::vector<Eigen::Index>& rows) {
  if (distances.rows() != distances.cols() || truly_similar.rows() != distances.rows() ||
      truly_similar.cols() != distances.cols())
    throw NumericalError("ROC: distance matrix " + std::to_string(distances.rows()) + " x " +
                         std::to_string(distances.cols()) + " does not match the ground truth " +
                         std::to_string(truly_similar.rows()) + " x " + std::to_string(truly_similar.cols()));
  std::vector<Eigen::Index> used = rows;
  if (used.empty()) {
    used.resize(static_cast<std::size_t>(distances.rows()));
    std::iota(used.begin(), used.end(), Eigen::Index{0});
  }
  LabelledPairs pairs;
  const std::size_t m = used.size();
  pairs.distances.reserve(m * (m - 1) / 2);
  pairs.truly_similar.reserve(m * (m - 1) / 2);
  for (std::size_t a = 0; a < m; ++a)
    for (std::size_t b = a + 1; b < m; ++b) {
      const Eigen::Index i = used[a], j = used[b];
      const double d = distances(i, j);
      if (std::isnan(d)) {
        ++pairs.missing;
        continue;
      }
      pairs.distances.push_back(d);
      pairs.truly_similar.push_back(truly_similar(i, j) ? 1 : 0);
    }
  return pairs;
}

RocCurve roc_curve(const LabelledPairs& pairs) {
  if (pairs.distances.size() != pairs.truly_similar.size())
    throw NumericalError("ROC: " + std::to_string(pairs.distances.size()) + " distances but " +
                         std::to_string(pairs.truly_similar.size()) + " labels");
  RocCurve curve;
  for (char similar : pairs.truly_similar) (similar ? curve.positives : curve.negatives) += 1;
  if (curve.positives == 0 || curve.negatives == 0)
    throw NumericalError("ROC: needs truly similar and truly dissimilar pairs, got " + std::to_string(curve.positives) +
                         " and " + std::to_string(curve.negatives));
  std::vector<std::size_t> order(pairs.distances.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return pairs.distances[a] < pairs.distances[b]; });
  const auto P = static_cast<double>(curve.positives), N = static_cast<double>(curve.negatives);
  curve.points.push_back(RocPoint{});
  RocPoint point;
  for (std::size_t k = 0; k < order.size();) {
    point.threshold = pairs.distances[order[k]];
    // The whole group of tied distances crosses the threshold together.
    for (; k < order.size() && pairs.distances[order[k]] == point.threshold; ++k)
      (pairs.truly_similar[order[k]] ? point.true_similar : point.false_similar) += 1;
    point.tpr = static_cast<double>(point.true_similar) / P;
    point.fpr = static_cast<double>(point.false_similar) / N;
    curve.points.push_back(point);
  }
  return curve;
}

double area_under_curve(const RocCurve& curve) {
  // Trapezoids in counts: sum of dfs * (ts_before + ts_after) / 2, over P N.
  double twice_area = 0.0;
  for (std::size_t k = 1; k < curve.points.size(); ++k) {
    const RocPoint& a = curve.points[k - 1];
    const RocPoint& b = curve.points[k];
    twice_area +=
        static_cast<double>(b.false_similar - a.false_similar) * static_cast<double>(a.true_similar + b.true_similar);
  }
  return twice_area / (2.0 * static_cast<double>(curve.positives) * static_cast<double>(curve.negatives));
}

double average_precision(const RocCurve& curve) {
  double sum = 0.0;
  for (std::size_t k = 1; k < curve.points.size(); ++k) {
    const RocPoint& a = curve.points[k - 1];
    const RocPoint& b = curve.points[k];
    const std::size_t new_positives = b.true_similar - a.true_similar;
    if (new_positives == 0) continue;
    const double precision =
        static_cast<double>(b.true_similar) / static_cast<double>(b.true_similar + b.false_similar);
    sum += static_cast<double>(new_positives) * precision;
  }
  return sum / static_cast<double>(curve.positives);
}

double tpr_at_fpr(const RocCurve& curve, double max_fpr) {
  double best = 0.0;
  for (const RocPoint& point : curve.points)
    if (point.fpr <= max_fpr) best = std::max(best, point.tpr);
  return best;
}

double equal_error_rate(const RocCurve& curve) {
  // g = FPR - (1 - TPR) rises from -1 at (0, 0) to 1 at (1, 1); find where it crosses 0.
  for (std::size_t k = 1; k < curve.points.size(); ++k) {
    const RocPoint& a = curve.points[k - 1];
    const RocPoint& b = curve.points[k];
    const double ga = a.fpr + a.tpr - 1.0, gb = b.fpr + b.tpr - 1.0;
    if (gb < 0.0) continue;
    const double s = gb > ga ? -ga / (gb - ga) : 0.0;
    return a.fpr + s * (b.fpr - a.fpr);
  }
  return 1.0;  // unreachable for a complete curve
}

RocSummary summarize(const RocCurve& curve) {
  RocSummary summary;
  summary.pairs = curve.positives + curve.negatives;
  summary.truly_similar = curve.positives;
  summary.auc = area_under_curve(curve);
  summary.average_precision = average_precision(curve);
  summary.tpr_at_fpr_5 = tpr_at_fpr(curve, 0.05);
  summary.tpr_at_fpr_10 = tpr_at_fpr(curve, 0.10);
  summary.equal_error_rate = equal_error_rate(curve);
  return summary;
}

namespace {

/// AUC (ties count 1/2) and AP (tied pairs share their group's precision) of pairs sorted by
/// distance in tie groups, each pair counted \p weight[k] times: the same numbers as
/// area_under_curve and average_precision of the pairs repeated that often.
std::pair<double, double> weighted_auc_ap(const std::vector<std::size_t>& group_ends, const std::vector<char>& similar,
                                          const std::vector<std::uint32_t>& weight) {
  double positives = 0.0, negatives = 0.0;
  for (std::size_t k = 0; k < similar.size(); ++k) (similar[k] ? positives : negatives) += weight[k];
  if (positives == 0.0 || negatives == 0.0) return {std::nan(""), std::nan("")};
  double negatives_below = 0.0, true_similar = 0.0, auc = 0.0, ap = 0.0;
  std::size_t begin = 0;
  for (const std::size_t end : group_ends) {
    double p = 0.0, n = 0.0;
    for (std::size_t k = begin; k < end; ++k) (similar[k] ? p : n) += weight[k];
    // A similar pair ranks before every dissimilar one at a larger distance, half of the tied ones.
    auc += p * (negatives - negatives_below - n) + 0.5 * p * n;
    negatives_below += n;
    true_similar += p;
    if (p > 0.0) ap += (p / positives) * true_similar / (true_similar + negatives_below);
    begin = end;
  }
  return {auc / (positives * negatives), ap};
}

}  // namespace

RocConfidence bootstrap_confidence(const LabelledPairs& pairs, int resamples, std::uint64_t seed, double level) {
  if (resamples < 1) throw NumericalError("bootstrap: at least one resample");
  if (!(level > 0.0 && level < 1.0)) throw NumericalError("bootstrap: the level must be in (0, 1)");
  roc_curve(pairs);  // the same checks
  const std::size_t m = pairs.distances.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return pairs.distances[a] < pairs.distances[b]; });
  std::vector<char> similar(m);
  std::vector<std::size_t> group_ends;
  for (std::size_t k = 0; k < m; ++k) {
    similar[k] = pairs.truly_similar[order[k]];
    if (k + 1 == m || pairs.distances[order[k + 1]] != pairs.distances[order[k]]) group_ends.push_back(k + 1);
  }
  Rng rng(seed);
  std::vector<double> aucs, aps;
  std::vector<std::uint32_t> weight(m);
  for (int r = 0; r < resamples; ++r) {
    std::fill(weight.begin(), weight.end(), 0u);
    for (std::size_t k = 0; k < m; ++k) ++weight[std::min(m - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(m)))];
    const auto [auc, ap] = weighted_auc_ap(group_ends, similar, weight);
    if (std::isnan(auc)) continue;
    aucs.push_back(auc);
    aps.push_back(ap);
  }
  RocConfidence confidence;
  confidence.level = level;
  confidence.resamples = static_cast<int>(aucs.size());
  if (aucs.empty()) throw NumericalError("bootstrap: no resample had both similar and dissimilar pairs");
  const auto quantile = [](std::vector<double>& values, double q) {
    std::sort(values.begin(), values.end());
    const double at = q * static_cast<double>(values.size() - 1);
    const auto below = static_cast<std::size_t>(std::floor(at));
    const std::size_t above = std::min(values.size() - 1, below + 1);
    return values[below] + (at - static_cast<double>(below)) * (values[above] - values[below]);
  };
  const double tail = (1.0 - level) / 2.0;
  confidence.auc_low = quantile(aucs, tail);
  confidence.auc_high = quantile(aucs, 1.0 - tail);
  confidence.average_precision_low = quantile(aps, tail);
  confidence.average_precision_high = quantile(aps, 1.0 - tail);
  return confidence;
}

}  // namespace seqsim
