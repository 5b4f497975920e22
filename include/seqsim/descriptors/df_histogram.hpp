#pragma once
/// \file
/// DF signature: the area-weighted histogram of the local diameter function over the vertices.
///
/// Gal, Shamir, Cohen-Or, "Pose-oblivious shape signature", IEEE TVCG 13(2), 2007, sections IV
/// (the function) and V (64 bins, each vertex weighted by its share of the area). Pose-oblivious:
/// it barely changes when a body moves its limbs, so it tells bodies apart, not poses.

#include "seqsim/descriptors/descriptor.hpp"
#include "seqsim/geometry/shape_diameter.hpp"

namespace seqsim {

struct DFHistogramParameters {
  /// Cone, rays, outlier rule, smoothing: the paper's values (see ShapeDiameterOptions).
  ShapeDiameterOptions diameter;
  /// Histogram bins over DF in [0, 1]; section V: "a histogram of 64 entries".
  int bins = 64;
};
void describe(ParameterList& list, DFHistogramParameters& params);
/// trim_low + trim_high < 1.
void validate(const DFHistogramParameters& params);

class DFHistogram final : public DescriptorWithParameters<DFHistogramParameters> {
 public:
  explicit DFHistogram(DFHistogramParameters params = {});
  std::string_view name() const override { return "df"; }
  std::string_view summary() const override;
  std::string_view citation() const override;
  /// Section VI: chi-square and the correlation coefficient "usually give better results"; for DF
  /// chi-square is the better of the two on the combined database (Table III).
  Metric default_metric() const override { return Metric::ChiSquare; }
  Invariance invariance() const override { return Invariance::similarity(); }
  /// \return params().bins values summing to 1. \throw NumericalError when no ray hits the inside.
  Eigen::VectorXd compute(const FrameContext& frame) const override;
};

}  // namespace seqsim
