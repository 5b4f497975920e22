#include "seqsim/descriptors/df_histogram.hpp"

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/pose_oblivious_values.hpp"

namespace seqsim {

std::vector<ParameterField> describe(DFHistogramParameters& p) {
  std::vector<ParameterField> fields = describe_fields(p.diameter);
  fields.push_back({"bins", &p.bins, "histogram bins over DF in [0, 1] (paper section V: 64)"});
  return fields;
}

void validate(const DFHistogramParameters& p) {
  validate(p.diameter, "df.");
  if (p.bins < 1 || p.bins > 100000) throw OptionError("df.bins must be in [1, 100000]");
}

DFHistogram::DFHistogram(DFHistogramParameters params) : DescriptorWithParameters(params, Metric::ChiSquare) {
  validate(params_);
}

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
