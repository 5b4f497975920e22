#pragma once
/// \file
/// Histograms of sampled values, deterministic for any thread count.

#include <Eigen/Core>
#include <functional>

namespace seqsim {

/// Bin of \p value in [0, upper) split into \p bins equal bins; values at or beyond \p upper go
/// to the last bin (so every sample counts and the histogram still sums to one), values at or
/// below 0 to the first. \throw NumericalError for NaN (a value or a range that is not a number).
int clamped_bin(double value, double upper, int bins);

/// The normalised histogram of \p count values whose bins (in [0, bins)) \p bin_of gives by
/// index, counted in parallel in fixed chunks with integer counts: the result does not depend
/// on the thread count. \throw NumericalError when \p count is 0.
Eigen::VectorXd counted_histogram(Eigen::Index count, int bins, const std::function<int(Eigen::Index)>& bin_of);

}  // namespace seqsim
