#include "seqsim/descriptors/sampled_histogram.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "seqsim/core/error.hpp"

namespace seqsim {

int clamped_bin(double value, double upper, int bins) {
  const double scaled = value / upper * bins;
  // Compared as doubles before the cast: a value far beyond the range (a frame much larger than
  // the run's first, or a tiny range) would overflow int, and NaN would land silently in bin 0.
  if (std::isnan(scaled))
    throw NumericalError("a histogram value is not a number (NaN): the frame has a non-finite coordinate or the "
                         "range is degenerate");
  if (scaled <= 0.0) return 0;
  if (scaled >= static_cast<double>(bins)) return bins - 1;
  return static_cast<int>(scaled);
}

Eigen::VectorXd counted_histogram(Eigen::Index count, int bins, const std::function<int(Eigen::Index)>& bin_of) {
  if (count <= 0) throw NumericalError("a histogram of no values");
  constexpr Eigen::Index chunk_size = 1 << 15;
  const Eigen::Index chunks = (count + chunk_size - 1) / chunk_size;
  std::vector<std::int64_t> counts(static_cast<std::size_t>(chunks) * static_cast<std::size_t>(bins), 0);
  tbb::parallel_for(Eigen::Index{0}, chunks, [&](Eigen::Index chunk) {
    std::int64_t* local = counts.data() + static_cast<std::size_t>(chunk) * static_cast<std::size_t>(bins);
    const Eigen::Index last = std::min(count, (chunk + 1) * chunk_size);
    for (Eigen::Index k = chunk * chunk_size; k < last; ++k) ++local[bin_of(k)];
  });
  Eigen::VectorXd histogram = Eigen::VectorXd::Zero(bins);
  for (std::size_t i = 0; i < counts.size(); ++i) histogram[static_cast<Eigen::Index>(i % static_cast<std::size_t>(bins))] += static_cast<double>(counts[i]);
  return histogram / static_cast<double>(count);
}

}  // namespace seqsim
