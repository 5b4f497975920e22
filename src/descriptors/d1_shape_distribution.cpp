#include "seqsim/descriptors/d1_shape_distribution.hpp"

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/shape_histogram.hpp"

namespace seqsim {

void describe(ParameterList& list, D1Parameters& p) {
  list.integer("samples", p.samples, Range::at_least(1), "random surface points (as D2: N = 1 million)");
  list.integer("bins", p.bins, Range::at_least(1), "histogram bins (Osada et al. 2002, 4.2: 64)");
  list.real("radius", p.radius, Range::positive(),
            "histogram covers [0, radius x L], L = run length unit (first frame's centroid-ball diameter)");
}

D1ShapeDistribution::D1ShapeDistribution(D1Parameters params) : DescriptorWithParameters(params, Metric::L2) {}

std::string_view D1ShapeDistribution::summary() const {
  return "histogram of distances from the surface centre of mass to random surface points";
}

std::string_view D1ShapeDistribution::citation() const {
  return "Osada et al., Shape distributions, ACM TOG 2002, section 3 (D1)";
}

Eigen::VectorXd D1ShapeDistribution::compute(const FrameContext& frame) const {
  if (!(frame.total_area() > 0.0)) throw NumericalError("d1: the surface has zero area");
  // The distances to the surface centroid of the frame's shared sample: the shell histogram.
  return shell_histogram(shared_surface_points(frame, params_.samples), params_.radius * frame.reference_length(),
                         params_.bins);
}

}  // namespace seqsim
