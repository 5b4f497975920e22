#pragma once
/// \file
/// Distances between descriptor vectors: the four metrics of the pose-oblivious signature paper
/// (Gal, Shamir, Cohen-Or 2007, section VI): L1, L2, chi-square and correlation coefficient.

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace seqsim {

/// A read-only view of a descriptor vector: a VectorXd or a contiguous segment of one, without a
/// copy (fused passes its components' parts).
using ConstVectorRef = Eigen::Ref<const Eigen::VectorXd>;

enum class Metric {
  L1,           ///< sum |a - b|
  L2,           ///< sqrt(sum (a - b)^2); the temporal-sequence paper's metric for every descriptor
  ChiSquare,    ///< sum (a - b)^2 / (a + b) over bins where a + b > 0
  Correlation,  ///< 1 - Pearson correlation of the two vectors, in [0, 2]
};

std::string_view metric_name(Metric metric);
/// Accepts "l1", "l2", "chi2" (or "chi-square"), "correlation" (or "corr"). \throw OptionError.
Metric parse_metric(std::string_view name);
std::vector<Metric> all_metrics();

/// \pre a and b have the same size. Chi-square expects non-negative entries (histograms).
double metric_distance(Metric metric, ConstVectorRef a, ConstVectorRef b);

}  // namespace seqsim
