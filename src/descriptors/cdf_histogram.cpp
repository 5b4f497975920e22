#include "seqsim/descriptors/cdf_histogram.hpp"

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/pose_oblivious_values.hpp"
#include "seqsim/descriptors/sampled_histogram.hpp"

namespace seqsim {

void describe(ParameterList& list, CDFHistogramParameters& p) {
  describe(list, p.diameter);
  describe(list, p.centricity);
  list.integer("df_bins", p.df_bins, Range::at_least(1), "DF bins of the 2-D histogram (paper section V: 64)");
  list.integer("cf_bins", p.cf_bins, Range::at_least(1), "CF bins of the 2-D histogram (paper section V: 32)");
}

void validate(const CDFHistogramParameters& p) {
  validate(p.diameter, "");
  if (static_cast<long>(p.df_bins) * p.cf_bins > 1000000)
    throw OptionError("df_bins x cf_bins must be at most 1000000");
}

CDFHistogram::CDFHistogram(CDFHistogramParameters params) : DescriptorWithParameters(params, Metric::ChiSquare) {}

std::string_view CDFHistogram::summary() const {
  return "pose-oblivious: joint area-weighted 2-D histogram of DF (rows) x CF (columns), unfolded";
}

std::string_view CDFHistogram::citation() const {
  return "Gal, Shamir, Cohen-Or, Pose-oblivious shape signature, IEEE TVCG 2007, V-VI";
}

Eigen::VectorXd CDFHistogram::compute(const FrameContext& frame) const {
  const Eigen::VectorXd& df = frame_shape_diameter(frame, params_.diameter).normalized;
  const Eigen::VectorXd& cf = frame_centricity(frame, params_.centricity).normalized;
  const Eigen::VectorXd& weights = frame_vertex_weights(frame);
  Eigen::VectorXd histogram = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(params_.df_bins) * params_.cf_bins);
  for (Eigen::Index i = 0; i < df.size(); ++i) {
    if (weights[i] <= 0.0) continue;
    const int row = clamped_bin(df[i], 1.0, params_.df_bins);
    const int column = clamped_bin(cf[i], 1.0, params_.cf_bins);
    histogram[static_cast<Eigen::Index>(row) * params_.cf_bins + column] += weights[i];
  }
  const double total = histogram.sum();
  if (!(total > 0.0)) throw NumericalError("cdf: the surface has zero area");
  return histogram / total;
}

}  // namespace seqsim
