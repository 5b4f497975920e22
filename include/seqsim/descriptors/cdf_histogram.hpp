#pragma once
/// \file
/// CDF signature: the joint area-weighted 2-D histogram of the local diameter (DF) and
/// centricity (CF) functions, unfolded into a vector.
///
/// Gal, Shamir, Cohen-Or, "Pose-oblivious shape signature", IEEE TVCG 13(2), 2007, section V
/// ("32 values for CF and 64 for DF") and VI (metrics on the matrix "unfolded as a 64 x 32
/// vector").

#include "seqsim/descriptors/descriptor.hpp"
#include "seqsim/geometry/centricity.hpp"
#include "seqsim/geometry/shape_diameter.hpp"

namespace seqsim {

struct CDFHistogramParameters {
  ShapeDiameterOptions diameter;   ///< as for df
  CentricityOptions centricity;    ///< as for cf
  int df_bins = 64;  ///< section V: 64 DF values
  int cf_bins = 32;  ///< section V: 32 CF values
};
void describe(ParameterList& list, CDFHistogramParameters& params);
/// trim_low + trim_high < 1; df_bins x cf_bins at most 1000000.
void validate(const CDFHistogramParameters& params);

class CDFHistogram final : public DescriptorWithParameters<CDFHistogramParameters> {
 public:
  explicit CDFHistogram(CDFHistogramParameters params = {});
  std::string_view name() const override { return "cdf"; }
  std::string_view summary() const override;
  std::string_view citation() const override;
  /// Section VI, Tables I-III: chi-square gives CDF's best results on every database.
  Metric default_metric() const override { return Metric::ChiSquare; }
  Invariance invariance() const override { return Invariance::similarity(); }
  /// \return df_bins x cf_bins values summing to 1, row-major: entry df_bin * cf_bins + cf_bin.
  Eigen::VectorXd compute(const FrameContext& frame) const override;
};

}  // namespace seqsim
