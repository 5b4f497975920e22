#pragma once
/// \file
/// Shell shape histogram with surface samples (SHss): the fraction of the surface area in each of
/// Ns concentric shells about the centre of mass. Rotation invariant by construction.
///
/// Ankerst, Kastenmueller, Kriegel, Seidl, "3D shape histograms for similarity search and
/// classification in spatial databases", SSD 1999; Huang, Hilton, Starck, 3DIM 2007, section 3.3
/// (Ns = 10, L2 distance).
///
/// Samples are area-weighted random surface points rather than vertices, so the histogram
/// measures area and does not change with tessellation density. Shells are equal-width over
/// [0, radius x L], L the run's reference length (see d2_shape_distribution.hpp for why); the
/// outermost shell also takes everything beyond, as Ankerst's outer shell extends to infinity.

#include "seqsim/descriptors/descriptor.hpp"

namespace seqsim {

struct SurfaceShellParameters {
  /// Shells; temporal-sequence paper 5.1.3: Ns = 10.
  int shells = 10;
  /// Outer radius in units of L (0.6 L holds a standing person about their centre of mass).
  double radius = 0.6;
  /// Area-weighted surface samples; as many as D2's pairs (paper 5.1.1: N = 1 million).
  int samples = 1'000'000;
};
std::vector<ParameterField> describe(SurfaceShellParameters& params);
void validate(const SurfaceShellParameters& params);

class SurfaceShellHistogram final : public DescriptorWithParameters<SurfaceShellParameters> {
 public:
  explicit SurfaceShellHistogram(SurfaceShellParameters params = {});
  std::string_view name() const override { return "surface-shell"; }
  std::string_view summary() const override;
  std::string_view citation() const override;
  Metric default_metric() const override { return Metric::L2; }
  Eigen::VectorXd compute(const FrameContext& frame) const override;
};

}  // namespace seqsim
