#include "seqsim/descriptors/sampled_histogram.hpp"

#include "seqsim/core/error.hpp"

namespace seqsim {

void throw_histogram_nan() {
  throw NumericalError("a histogram value is not a number (NaN): the frame has a non-finite coordinate or the "
                       "range is degenerate");
}

void throw_histogram_empty() { throw NumericalError("a histogram of no values"); }

}  // namespace seqsim
