#pragma once
/// \file
/// Spherical-coordinate shape histograms after PCA alignment, with surface samples (SHsp,
/// `surface-spherical-pca`) and volume samples (SHvp, `volume-spherical-pca`).
///
/// Ankerst, Kastenmueller, Kriegel, Seidl, "3D shape histograms for similarity search and
/// classification in spatial databases", SSD 1999; Huang, Hilton, Starck, "Shape similarity for 3D
/// video sequences of people", IJCV 2010, section 3.3 and 5.1.3 (Ns = 10, Nb = 20, L2).
///
/// The samples are rotated into their principal axes before binning: the polar axis is the first
/// principal axis (largest variance; vertical for a standing person), the azimuth starts at the
/// second, and the third is their cross product. Signs: the first two axes point to the side of
/// positive skewness of the samples along them (see principal_axes()). The paper finds this the
/// weakest variant: near-equal eigenvalues or near-zero skewness make the axes flip between
/// similar frames.

#include "seqsim/descriptors/descriptor.hpp"
#include "seqsim/descriptors/shape_histogram.hpp"

namespace seqsim {

/// The normalised spherical histogram of \p points in their principal axes (layout
/// SphericalGrid::index), radius in units of \p length.
Eigen::VectorXd pca_spherical_histogram(const WeightedPoints& points, const SphericalBinParameters& bins,
                                        double length);

struct SurfaceSphericalPcaParameters {
  SphericalBinParameters bins;
  /// Area-weighted surface samples; as many as D2's pairs (paper 5.1.1: N = 1 million).
  int samples = 1'000'000;
};
std::vector<ParameterField> describe(SurfaceSphericalPcaParameters& params);
void validate(const SurfaceSphericalPcaParameters& params);

class SurfaceSphericalPcaHistogram final : public DescriptorWithParameters<SurfaceSphericalPcaParameters> {
 public:
  explicit SurfaceSphericalPcaHistogram(SurfaceSphericalPcaParameters params = {});
  std::string_view name() const override { return "surface-spherical-pca"; }
  std::string_view summary() const override;
  std::string_view citation() const override;
  Metric default_metric() const override { return Metric::L2; }
  /// \return shells x polar_bins x 2 polar_bins values summing to 1. \throw NumericalError on a
  /// zero-area surface.
  Eigen::VectorXd compute(const FrameContext& frame) const override;
};

struct VolumeSphericalPcaParameters {
  SphericalBinParameters bins;
  VolumeSamplingParameters volume;
};
std::vector<ParameterField> describe(VolumeSphericalPcaParameters& params);
void validate(const VolumeSphericalPcaParameters& params);

class VolumeSphericalPcaHistogram final : public DescriptorWithParameters<VolumeSphericalPcaParameters> {
 public:
  explicit VolumeSphericalPcaHistogram(VolumeSphericalPcaParameters params = {});
  std::string_view name() const override { return "volume-spherical-pca"; }
  std::string_view summary() const override;
  std::string_view citation() const override;
  Metric default_metric() const override { return Metric::L2; }
  /// \throw NumericalError when the frame has no interior.
  Eigen::VectorXd compute(const FrameContext& frame) const override;
};

}  // namespace seqsim
