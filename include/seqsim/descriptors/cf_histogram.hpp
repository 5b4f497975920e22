#pragma once
/// \file
/// CF signature: the area-weighted histogram of the centricity function over the vertices.
///
/// Gal, Shamir, Cohen-Or, "Pose-oblivious shape signature", IEEE TVCG 13(2), 2007, section V.

#include "seqsim/descriptors/descriptor.hpp"
#include "seqsim/geometry/centricity.hpp"

namespace seqsim {

struct CFHistogramParameters {
  /// Exact or the midpoint rule over cells, short-cut edges (see CentricityOptions).
  CentricityOptions centricity;
  /// Histogram bins over CF in [0, 1]. The paper gives 64 entries for its 1-D signatures
  /// (section V, shape distributions and DF) and 32 for the CF axis of the 2-D CDF only; 64 here.
  int bins = 64;
};
void describe(ParameterList& list, CFHistogramParameters& params);

class CFHistogram final : public DescriptorWithParameters<CFHistogramParameters> {
 public:
  explicit CFHistogram(CFHistogramParameters params = {});
  std::string_view name() const override { return "cf"; }
  std::string_view summary() const override;
  std::string_view citation() const override;
  /// Section VI and Table III: chi-square is CF's best metric on the combined database.
  Metric default_metric() const override { return Metric::ChiSquare; }
  Invariance invariance() const override { return Invariance::similarity(); }
  /// \return params().bins values summing to 1.
  Eigen::VectorXd compute(const FrameContext& frame) const override;
};

}  // namespace seqsim
