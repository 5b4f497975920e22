#pragma once
/// \file
/// Histograms of a random variable sampled on a surface, deterministic for any thread count.

#include <Eigen/Core>
#include <cstdint>
#include <functional>

#include "seqsim/core/random.hpp"

namespace seqsim {

/// Bin of \p value in [0, upper) split into \p bins equal bins; values at or beyond \p upper go
/// to the last bin (so every sample counts and the histogram still sums to one), values at or
/// below 0 to the first. \throw NumericalError for NaN (a value or a range that is not a number).
int clamped_bin(double value, double upper, int bins);

/// Draws \p samples values with \p draw_bin (which returns a bin in [0, bins)) and returns the
/// normalised histogram. Work is split into fixed chunks, each with its own generator seeded by
/// derive_seed(seed, 0, stream, chunk), and counts are integers: the result does not depend on
/// how TBB schedules the chunks.
Eigen::VectorXd sampled_histogram(int samples, int bins, std::uint64_t seed, std::uint64_t stream,
                                  const std::function<int(Rng&)>& draw_bin);

}  // namespace seqsim
