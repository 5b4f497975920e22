#pragma once
/// \file
/// Shell shape histogram with volume samples (SHvs, `volume-shell`): the fraction of the interior
/// volume in each of Ns concentric shells about the centre of mass. Rotation invariant by
/// construction.
///
/// Ankerst, Kastenmueller, Kriegel, Seidl, "3D shape histograms for similarity search and
/// classification in spatial databases", SSD 1999; Huang, Hilton, Starck, IJCV 2010, section 3.3
/// (the volume descriptor accumulates the voxels of the interior) and 5.1.3 (Ns = 10, L2).
///
/// Volume samples: the frame's interior voxels (OpenVDB, shared with the other volume
/// descriptors), weighted by their inside fraction; shells about the centre of mass of the solid,
/// equal-width over [0, radius x L] as for surface-shell.

#include "seqsim/descriptors/descriptor.hpp"
#include "seqsim/descriptors/shape_histogram.hpp"

namespace seqsim {

struct VolumeShellParameters {
  /// Shells; temporal-sequence paper 5.1.3: Ns = 10.
  int shells = 10;
  /// Outer radius in units of L, as for surface-shell.
  double radius = 0.6;
  VolumeSamplingParameters volume;
};
std::vector<ParameterField> describe(VolumeShellParameters& params);
void validate(const VolumeShellParameters& params);

class VolumeShellHistogram final : public DescriptorWithParameters<VolumeShellParameters> {
 public:
  explicit VolumeShellHistogram(VolumeShellParameters params = {});
  std::string_view name() const override { return "volume-shell"; }
  std::string_view summary() const override;
  std::string_view citation() const override;
  Metric default_metric() const override { return Metric::L2; }
  /// \return params().shells values summing to 1. \throw NumericalError when the frame has no
  /// interior.
  Eigen::VectorXd compute(const FrameContext& frame) const override;
};

}  // namespace seqsim
