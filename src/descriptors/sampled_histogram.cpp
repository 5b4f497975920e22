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

Eigen::VectorXd sampled_histogram(int samples, int bins, std::uint64_t seed, std::uint64_t stream,
                                  const std::function<int(Rng&)>& draw_bin) {
  constexpr int chunk_size = 1 << 15;
  const int chunks = (samples + chunk_size - 1) / chunk_size;
  std::vector<std::int64_t> counts(static_cast<std::size_t>(chunks) * static_cast<std::size_t>(bins), 0);
  tbb::parallel_for(0, chunks, [&](int chunk) {
    Rng rng(derive_seed(seed, 0, stream, static_cast<std::uint64_t>(chunk)));
    std::int64_t* local = counts.data() + static_cast<std::size_t>(chunk) * static_cast<std::size_t>(bins);
    const int count = std::min(chunk_size, samples - chunk * chunk_size);
    for (int k = 0; k < count; ++k) ++local[draw_bin(rng)];
  });
  Eigen::VectorXd histogram = Eigen::VectorXd::Zero(bins);
  for (int chunk = 0; chunk < chunks; ++chunk)
    for (int b = 0; b < bins; ++b)
      histogram[b] += static_cast<double>(counts[static_cast<std::size_t>(chunk) * static_cast<std::size_t>(bins) + static_cast<std::size_t>(b)]);
  return histogram / static_cast<double>(samples);
}

}  // namespace seqsim
