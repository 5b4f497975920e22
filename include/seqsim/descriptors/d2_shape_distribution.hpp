#pragma once
/// \file
/// Shape distribution D2: the histogram of distances between random pairs of surface points.
///
/// Osada, Funkhouser, Chazelle, Dobkin, "Shape distributions", ACM TOG 21(4), 2002;
/// as used in Huang, Hilton, Starck, "A study of shape similarity for temporal surface sequences
/// of people",
/// 3DIM 2007, section 3.1 and 5.1.1 (N = 1 million pairs, L2 distance).
///
/// Scale: distances are binned over [0, range x L] with L the run's reference length (the
/// diameter of the centroid-centred ball holding the first frame). A whole sequence scaled uniformly gives the same
/// descriptors, while frames of one sequence share one scale, so a pose that spreads the body
/// shows up as longer distances instead of being normalised away (Osada's per-model mean
/// normalisation would hide exactly the differences a transition finder needs).

#include "seqsim/descriptors/descriptor.hpp"

namespace seqsim {

struct D2Parameters {
  /// Random point pairs; temporal-sequence paper 5.1.1: N = 1 million, where AUC stops improving.
  int samples = 1'000'000;
  /// Histogram bins; 64 as in Osada et al. section 4.2 (B = 64 for the piecewise-linear D2).
  int bins = 64;
  /// Upper end of the histogram in units of L: 1.2 = the diameter of the 0.6 L ball that the
  /// shell histograms cover; longer pairs fall into the last bin.
  double range = 1.2;
};
void describe(ParameterList& list, D2Parameters& params);

class D2ShapeDistribution final : public DescriptorWithParameters<D2Parameters> {
 public:
  explicit D2ShapeDistribution(D2Parameters params = {});
  std::string_view name() const override { return "d2"; }
  std::string_view summary() const override;
  std::string_view citation() const override;
  Metric default_metric() const override { return Metric::L2; }
  Invariance invariance() const override { return Invariance::similarity(); }
  /// \return params().bins values summing to 1. \throw NumericalError on a zero-area surface.
  Eigen::VectorXd compute(const FrameContext& frame) const override;
};

}  // namespace seqsim
