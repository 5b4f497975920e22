#include "seqsim/descriptors/d2_shape_distribution.hpp"

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/sampled_histogram.hpp"
#include "seqsim/descriptors/shape_histogram.hpp"

namespace seqsim {

void describe(ParameterList& list, D2Parameters& p) {
  // At least 2: one point would pair with itself.
  list.integer("samples", p.samples, Range::at_least(2), "random point pairs (temporal-sequence paper 5.1.1: N = 1 million)");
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
  // N pairs of the frame's shared sample, point k with point k + 1 (the last with the first). The
  // points are independent and uniform over the surface, so each pair is a pair of independent
  // uniform points, as Osada et al. draw them; neighbouring pairs share a point, which on the
  // captures left the histogram's sampling noise and the AP as they were with a second sample
  // of D2's own, at half the draws (docs/descriptors.md).
  const Vertices& points = shared_surface_points(frame, params_.samples).points;
  const Eigen::Index count = points.rows();
  const double upper = params_.range * frame.reference_length();
  return counted_histogram(count, params_.bins, [&](Eigen::Index k) {
    const Eigen::Index next = k + 1 == count ? 0 : k + 1;
    return clamped_bin((points.row(k) - points.row(next)).norm(), upper, params_.bins);
  });
}

}  // namespace seqsim
