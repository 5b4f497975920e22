#include "seqsim/descriptors/cf_histogram.hpp"

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/pose_oblivious_values.hpp"

namespace seqsim {

void describe(ParameterList& list, CFHistogramParameters& p) {
  describe(list, p.centricity);
  list.integer("bins", p.bins, Range::between(1, 100000), "histogram bins over CF in [0, 1] (64, as the paper's 1-D signatures)");
}

CFHistogram::CFHistogram(CFHistogramParameters params) : DescriptorWithParameters(params, Metric::ChiSquare) {}

std::string_view CFHistogram::summary() const {
  return "pose-oblivious: area-weighted histogram of the centricity function (mean geodesic distance)";
}

std::string_view CFHistogram::citation() const {
  return "Gal, Shamir, Cohen-Or, Pose-oblivious shape signature, IEEE TVCG 2007, V";
}

Eigen::VectorXd CFHistogram::compute(const FrameContext& frame) const {
  const CentricityValues& cf = frame_centricity(frame, params_.centricity);
  return weighted_unit_histogram(cf.normalized, frame_vertex_weights(frame), params_.bins);
}

}  // namespace seqsim
