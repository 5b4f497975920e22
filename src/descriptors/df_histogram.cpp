#include "seqsim/descriptors/df_histogram.hpp"

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/pose_oblivious_values.hpp"

namespace seqsim {

void describe(ParameterList& list, DFHistogramParameters& p) {
  describe(list, p.diameter);
  list.integer("bins", p.bins, Range::between(1, 100000), "histogram bins over DF in [0, 1] (paper section V: 64)");
}

void validate(const DFHistogramParameters& p) { validate(p.diameter, ""); }

DFHistogram::DFHistogram(DFHistogramParameters params) : DescriptorWithParameters(params, Metric::ChiSquare) {}

std::string_view DFHistogram::summary() const {
  return "pose-oblivious: area-weighted histogram of the local diameter (shape diameter) function, Embree rays";
}

std::string_view DFHistogram::citation() const {
  return "Gal, Shamir, Cohen-Or, Pose-oblivious shape signature, IEEE TVCG 2007, IV-V";
}

Eigen::VectorXd DFHistogram::compute(const FrameContext& frame) const {
  const ShapeDiameterValues& df = frame_shape_diameter(frame, params_.diameter);
  return weighted_unit_histogram(df.normalized, frame_vertex_weights(frame), params_.bins);
}

}  // namespace seqsim
