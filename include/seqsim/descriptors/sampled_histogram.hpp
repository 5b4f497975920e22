#pragma once
/// \file
/// Histograms of sampled values, deterministic for any thread count.

#include <tbb/parallel_for.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace seqsim {

/// Throw the NumericalErrors of clamped_bin (a value that is not a number) and of
/// counted_histogram (no values).
[[noreturn]] void throw_histogram_nan();
[[noreturn]] void throw_histogram_empty();

/// Bin of \p value in [0, upper) split into \p bins equal bins; values at or beyond \p upper go
/// to the last bin (so every sample counts and the histogram still sums to one), values at or
/// below 0 to the first. \throw NumericalError for NaN (a value or a range that is not a number).
/// Inline: the sampled histograms call it a million times per frame.
inline int clamped_bin(double value, double upper, int bins) {
  const double scaled = value / upper * bins;
  // Compared as doubles before the cast: a value far beyond the range (a frame much larger than
  // the run's first, or a tiny range) would overflow int, and NaN would land silently in bin 0.
  if (std::isnan(scaled)) throw_histogram_nan();
  if (scaled <= 0.0) return 0;
  if (scaled >= static_cast<double>(bins)) return bins - 1;
  return static_cast<int>(scaled);
}

/// The normalised histogram of \p count values from integer counts kept per chunk of values
/// (chunk-major, \p bins per chunk); exact for any chunk order.
inline Eigen::VectorXd histogram_of_counts(const std::vector<std::int64_t>& counts, int bins, Eigen::Index count) {
  Eigen::VectorXd histogram = Eigen::VectorXd::Zero(bins);
  for (std::size_t i = 0; i < counts.size(); ++i)
    histogram[static_cast<Eigen::Index>(i % static_cast<std::size_t>(bins))] += static_cast<double>(counts[i]);
  return histogram / static_cast<double>(count);
}

/// The normalised histogram of \p count values whose bins (in [0, bins)) \p bin_of gives by
/// index, counted in parallel in fixed chunks with integer counts: the result does not depend
/// on the thread count. \throw NumericalError when \p count is 0.
template <class BinOf>
Eigen::VectorXd counted_histogram(Eigen::Index count, int bins, const BinOf& bin_of) {
  if (count <= 0) throw_histogram_empty();
  constexpr Eigen::Index chunk_size = 1 << 15;
  const Eigen::Index chunks = (count + chunk_size - 1) / chunk_size;
  std::vector<std::int64_t> counts(static_cast<std::size_t>(chunks) * static_cast<std::size_t>(bins), 0);
  tbb::parallel_for(Eigen::Index{0}, chunks, [&](Eigen::Index chunk) {
    std::int64_t* local = counts.data() + static_cast<std::size_t>(chunk) * static_cast<std::size_t>(bins);
    const Eigen::Index last = std::min(count, (chunk + 1) * chunk_size);
    for (Eigen::Index k = chunk * chunk_size; k < last; ++k) ++local[bin_of(k)];
  });
  return histogram_of_counts(counts, bins, count);
}

}  // namespace seqsim
