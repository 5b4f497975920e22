#include "seqsim/evaluation/roc.hpp"

#include <catch2/catch.hpp>

#include <cmath>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"

using namespace seqsim;

namespace {
LabelledPairs pairs(std::vector<double> distances, std::vector<char> similar) {
  return {std::move(distances), std::move(similar)};
}
}  // namespace

TEST_CASE("perfect, reversed and tied rankings give AUC 1, 0 and 1/2") {
  const RocCurve perfect = roc_curve(pairs({0.1, 0.2, 0.3, 0.4, 0.5}, {1, 1, 0, 0, 0}));
  CHECK(area_under_curve(perfect) == 1.0);
  CHECK(average_precision(perfect) == 1.0);
  CHECK(equal_error_rate(perfect) == 0.0);
  CHECK(tpr_at_fpr(perfect, 0.0) == 1.0);

  const RocCurve reversed = roc_curve(pairs({0.1, 0.2, 0.3, 0.4, 0.5}, {0, 0, 0, 1, 1}));
  CHECK(area_under_curve(reversed) == 0.0);
  CHECK(equal_error_rate(reversed) == 1.0);
  CHECK(tpr_at_fpr(reversed, 0.5) == 0.0);

  const RocCurve tied = roc_curve(pairs({0.7, 0.7, 0.7, 0.7}, {1, 0, 0, 1}));
  CHECK(area_under_curve(tied) == 0.5);
  CHECK(tied.points.size() == 2);  // (0, 0) and one step to (1, 1)
  CHECK(average_precision(tied) == 0.5);
  CHECK(equal_error_rate(tied) == 0.5);
  CHECK(tpr_at_fpr(tied, 0.99) == 0.0);  // only all-or-nothing thresholds exist
}

TEST_CASE("ROC of a hand-made ranking") {
  // Ranked: 1 pos, 2 neg, 3 pos, 4 neg (P = N = 2).
  // Points (fpr, tpr): (0,0) (0,.5) (.5,.5) (.5,1) (1,1): AUC = 0.5*0.5 + 0.5*1 = 0.75.
  // AP = (1/1 + 2/3) / 2 = 5/6. EER: g = fpr + tpr - 1 crosses 0 at (.5,.5): 0.5.
  const RocCurve curve = roc_curve(pairs({4.0, 1.0, 3.0, 2.0}, {0, 1, 1, 0}));
  REQUIRE(curve.points.size() == 5);
  CHECK(curve.points[2].threshold == 2.0);
  CHECK(curve.points[2].true_similar == 1);
  CHECK(curve.points[2].false_similar == 1);
  CHECK(area_under_curve(curve) == Approx(0.75));
  CHECK(average_precision(curve) == Approx(5.0 / 6.0));
  CHECK(equal_error_rate(curve) == Approx(0.5));
  CHECK(tpr_at_fpr(curve, 0.05) == Approx(0.5));
  CHECK(tpr_at_fpr(curve, 0.5) == Approx(1.0));
}

TEST_CASE("a tie between a similar and a dissimilar pair is one diagonal step") {
  // Distances 1 (pos), 2 (pos), 2 (neg), 3 (neg): the tie counts 1/2 in AUC.
  // Mann-Whitney: pairs (pos, neg) = 4; pos 1 beats both; pos 2 ties neg 2 and beats neg 3:
  // (2 + 1.5) / 4 = 0.875. AP: first pos at precision 1; the tie group {pos, neg} reaches
  // ts 2 of 3 predicted: (1 + 2/3) / 2 = 5/6.
  const RocCurve curve = roc_curve(pairs({1.0, 2.0, 2.0, 3.0}, {1, 1, 0, 0}));
  REQUIRE(curve.points.size() == 4);
  CHECK(area_under_curve(curve) == Approx(0.875));
  CHECK(average_precision(curve) == Approx(5.0 / 6.0));
  // EER on the diagonal from (0, .5) to (.5, 1): fpr + tpr - 1 = 0 at fpr = 0.25.
  CHECK(equal_error_rate(curve) == Approx(0.25));
  const RocSummary summary = summarize(curve);
  CHECK(summary.pairs == 4);
  CHECK(summary.truly_similar == 2);
  CHECK(summary.auc == Approx(0.875));
}

TEST_CASE("upper_triangle_pairs takes i < j of the chosen rows") {
  Eigen::MatrixXd D(3, 3);
  D << 0, 1, 2,  //
      1, 0, 3,   //
      2, 3, 0;
  SimilarityMask truth(3, 3);
  truth << true, true, false,  //
      true, true, false,       //
      false, false, true;
  const LabelledPairs all = upper_triangle_pairs(D, truth);
  CHECK(all.distances == std::vector<double>{1, 2, 3});
  CHECK(all.truly_similar == std::vector<char>{1, 0, 0});
  const LabelledPairs some = upper_triangle_pairs(D, truth, {1, 2});
  CHECK(some.distances == std::vector<double>{3});
  CHECK(all.missing == 0);
  D(0, 2) = D(2, 0) = std::nan("");  // a descriptor could not describe frame 2 against frame 0
  const LabelledPairs known = upper_triangle_pairs(D, truth);
  CHECK(known.distances == std::vector<double>{1, 3});
  CHECK(known.truly_similar == std::vector<char>{1, 0});
  CHECK(known.missing == 1);
  CHECK_THROWS_AS(upper_triangle_pairs(Eigen::MatrixXd::Zero(2, 2), truth), NumericalError);
}

TEST_CASE("ROC needs both kinds of pairs") {
  CHECK_THROWS_AS(roc_curve(pairs({1, 2}, {1, 1})), NumericalError);
  CHECK_THROWS_AS(roc_curve(pairs({1, 2}, {0, 0})), NumericalError);
  CHECK_THROWS_AS(roc_curve(pairs({1, 2}, {0})), NumericalError);
}

TEST_CASE("bootstrap intervals of AUC and AP: exact for a perfect ranking, about the sampling error otherwise") {
  const LabelledPairs perfect = pairs({0.1, 0.2, 0.3, 0.4, 0.5, 0.6}, {1, 1, 0, 0, 0, 0});
  const RocConfidence exact = bootstrap_confidence(perfect, 50, 3);
  CHECK(exact.auc_low == 1.0);
  CHECK(exact.auc_high == 1.0);
  CHECK(exact.average_precision_low == 1.0);
  CHECK(exact.average_precision_high == 1.0);
  CHECK(exact.resamples <= 50);
  CHECK(exact.resamples > 40);  // a resample without a similar pair is skipped

  // 2,000 pairs, 10% similar, similar ones shifted: the interval holds the sample's own AUC and
  // is about as wide as the normal approximation of the AUC's standard error (Hanley and
  // McNeil 1982) says.
  Rng rng(17);
  LabelledPairs sample;
  for (int k = 0; k < 2000; ++k) {
    const bool similar = rng.uniform() < 0.1;
    sample.distances.push_back(rng.uniform() + (similar ? -0.4 : 0.0));
    sample.truly_similar.push_back(similar ? 1 : 0);
  }
  const RocCurve curve = roc_curve(sample);
  const double auc = area_under_curve(curve), ap = average_precision(curve);
  const RocConfidence c = bootstrap_confidence(sample, 400, 5);
  CHECK(c.resamples == 400);
  CHECK(c.auc_low < auc);
  CHECK(auc < c.auc_high);
  CHECK(c.average_precision_low < ap);
  CHECK(ap < c.average_precision_high);
  const double P = static_cast<double>(curve.positives), N = static_cast<double>(curve.negatives);
  const double q1 = auc / (2 - auc), q2 = 2 * auc * auc / (1 + auc);
  const double se = std::sqrt((auc * (1 - auc) + (P - 1) * (q1 - auc * auc) + (N - 1) * (q2 - auc * auc)) / (P * N));
  CHECK(c.auc_high - c.auc_low > 0.5 * 2 * 1.96 * se);
  CHECK(c.auc_high - c.auc_low < 2.0 * 2 * 1.96 * se);
  CHECK_THROWS_AS(bootstrap_confidence(pairs({0.1, 0.2}, {1, 1}), 10, 1), NumericalError);
}
