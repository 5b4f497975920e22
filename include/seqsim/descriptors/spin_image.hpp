#pragma once
/// \file
/// Global spin image (`spin-image`): the 2D histogram of surface points in object-centred
/// cylindrical coordinates about the first principal axis through the centre of mass, alpha the
/// signed distance along the axis and beta the distance from it.
///
/// Johnson, Hebert, "Using spin images for efficient object recognition in cluttered 3D scenes",
/// IEEE PAMI 21(5), 1999; in the global form of Huang, Hilton, Starck, "Shape similarity for 3D
/// video sequences of people", IJCV 2010, section 3.2 (centre of mass and first PCA axis of the
/// mesh) and 5.1.2 (Nb = Nb_alpha = Nb_beta = 40, normalised, L2).
///
/// Samples are area-weighted surface points rather than the paper's vertices (vertex density
/// follows the tessellation). The axis is oriented towards positive skewness along it. Because
/// (alpha, beta) are unchanged by any reflection, a shape and its mirror image have the same spin
/// image: the reflective ambiguity the paper observes on the sprint motion (5.2).

#include "seqsim/descriptors/descriptor.hpp"

namespace seqsim {

struct SpinImageParameters {
  /// Bins per coordinate, Nb = Nb_alpha = Nb_beta; temporal-sequence paper 5.1.2: Nb = 40.
  int bins = 40;
  /// Support in units of L: alpha over [-radius L, radius L], beta over [0, radius L] (the 0.6 L
  /// ball of the shell histograms); points beyond are counted in the edge bins.
  double radius = 0.6;
  /// Area-weighted surface samples; as many as D2's pairs (paper 5.1.1: N = 1 million).
  int samples = 1'000'000;
};
void describe(ParameterList& list, SpinImageParameters& params);

class SpinImage final : public DescriptorWithParameters<SpinImageParameters> {
 public:
  explicit SpinImage(SpinImageParameters params = {});
  std::string_view name() const override { return "spin-image"; }
  std::string_view summary() const override;
  std::string_view citation() const override;
  Metric default_metric() const override { return Metric::L2; }
  Invariance invariance() const override { return Invariance::similarity(); }
  /// \return bins x bins values (alpha-major) summing to 1. \throw NumericalError on a zero-area
  /// surface.
  Eigen::VectorXd compute(const FrameContext& frame) const override;
};

}  // namespace seqsim
