#pragma once
/// \file
/// Shape distribution D1: the histogram of distances from the surface's centre of mass to random
/// surface points (Osada, Funkhouser, Chazelle, Dobkin, "Shape distributions", ACM TOG 2002,
/// section 3; Gal, Shamir, Cohen-Or 2007 compare against it as "D1").
///
/// Scale: binned over [0, radius x L], L the run's reference length, as for D2 (see there why).

#include "seqsim/descriptors/descriptor.hpp"

namespace seqsim {

struct D1Parameters {
  /// Random surface points; the same N = 1 million as D2 (temporal-sequence paper 5.1.1).
  int samples = 1'000'000;
  /// Histogram bins, as for D2 (Osada et al. 4.2: 64).
  int bins = 64;
  /// Upper end in units of L: the 0.6 L ball about the centroid that the shell histograms cover.
  double radius = 0.6;
};
void describe(ParameterList& list, D1Parameters& params);

class D1ShapeDistribution final : public DescriptorWithParameters<D1Parameters> {
 public:
  explicit D1ShapeDistribution(D1Parameters params = {});
  std::string_view name() const override { return "d1"; }
  std::string_view summary() const override;
  std::string_view citation() const override;
  Metric default_metric() const override { return Metric::L2; }
  Invariance invariance() const override { return Invariance::similarity(); }
  Eigen::VectorXd compute(const FrameContext& frame) const override;
};

}  // namespace seqsim
