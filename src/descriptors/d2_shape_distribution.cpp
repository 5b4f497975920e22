#include "seqsim/descriptors/d2_shape_distribution.hpp"

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/descriptors/sampled_histogram.hpp"
#include "seqsim/descriptors/shape_histogram.hpp"

namespace seqsim {

void describe(ParameterList& list, D2Parameters& p) {
  list.integer("samples", p.samples, Range::at_least(1), "random point pairs (temporal-sequence paper 5.1.1: N = 1 million)");
  list.integer("bins", p.bins, Range::at_least(1), "histogram bins (Osada et al. 2002, 4.2: 64)");
  list.real("range", p.range, Range::positive(),
            "histogram covers [0, range x L], L = run length unit (first frame's centroid-ball diameter)");
}

D2ShapeDistribution::D2ShapeDistribution(D2Parameters params) : DescriptorWithParameters(params, Metric::L2) {}

std::string_view D2ShapeDistribution::summary() const {
  return "histogram of distances between random pairs of area-weighted surface points";
}

std::string_view D2ShapeDistribution::citation() const {
  return "Osada et al., Shape distributions, ACM TOG 2002; Huang, Hilton, Starck, 3DIM 2007, 3.1";
}

Eigen::VectorXd D2ShapeDistribution::compute(const FrameContext& frame) const {
  if (!(frame.total_area() > 0.0)) throw NumericalError("d2: the surface has zero area");
  // N independent pairs, as Osada et al. draw them: point k of the frame's shared sample with
  // point k of a second sample of D2's own. (Pairing the shared sample with itself, k with
  // k + 1, would save the second sample, but neighbouring pairs would share a point.) The second
  // sample is binned as it is drawn, never stored.
  const Vertices& first = shared_surface_points(frame, params_.samples).points;
  const double upper = params_.range * frame.reference_length();
  return counted_surface_histogram(frame, params_.samples, hash_name(name()), params_.bins,
                                   [&](int k, const Eigen::Vector3d& point) {
                                     return clamped_bin((first.row(k) - point.transpose()).norm(), upper, params_.bins);
                                   });
}

}  // namespace seqsim
