#pragma once
/// \file
/// The six shape histograms of the temporal-sequence papers as one descriptor, parameterised by
/// what it counts (surface area or interior volume) and how it partitions space (shells, or
/// spherical-coordinate bins aligned by PCA or compared up to rotation):
///
/// | name                        | paper | sampling | partition                                   |
/// |-----------------------------|-------|----------|---------------------------------------------|
/// | `surface-shell`             | SHss  | surface  | shells about the centre of mass             |
/// | `surface-spherical-pca`     | SHsp  | surface  | spherical bins in the principal axes        |
/// | `surface-spherical-rotation`| SHsr  | surface  | spherical bins, up to rotation about up     |
/// | `volume-shell`              | SHvs  | volume   | shells                                      |
/// | `volume-spherical-pca`      | SHvp  | volume   | spherical bins in the principal axes        |
/// | `volume-spherical-rotation` | SHvr  | volume   | spherical bins, up to rotation about up     |
///
/// Ankerst, Kastenmueller, Kriegel, Seidl, "3D shape histograms for similarity search and
/// classification in spatial databases", SSD 1999; Huang, Hilton, Starck, 3DIM 2007 and IJCV
/// 2010, sections 3.3 and 5.1.3 (Ns = 10 shells, Nb = 20 polar bins, 2 Nb azimuth bins, L2).
///
/// Surface samples are area-weighted random points (the histogram measures area, not
/// tessellation density); volume samples are the interior voxels of the frame's shared
/// voxelization (frame_volume.hpp). Radii are in units of L, the run's reference length. PCA
/// alignment: principal_axes() (the paper's weakest variant: near-equal eigenvalues or near-zero
/// skewness flip the axes between similar frames). Rotation search: spherical_histogram_rotation.hpp.

#include "seqsim/descriptors/descriptor.hpp"
#include "seqsim/descriptors/shape_histogram.hpp"
#include "seqsim/descriptors/spherical_histogram_rotation.hpp"

namespace seqsim {

/// What a shape histogram counts.
enum class HistogramSampling { surface, volume };
/// How a shape histogram partitions space.
enum class HistogramPartition {
  shells,             ///< concentric shells: rotation invariant by construction
  spherical_pca,      ///< spherical-coordinate bins in the samples' principal axes
  spherical_rotation  ///< spherical-coordinate bins about the up axis, compared up to rotation
};

struct ShapeHistogramParameters {
  /// Shells, polar bins (spherical partitions only) and outer radius (paper 5.1.3).
  SphericalBinParameters bins;
  /// Surface sampling: area-weighted surface samples, as many as D2's pairs (paper 5.1.1: N = 1 million).
  int samples = 1'000'000;
  /// Volume sampling: the voxelization.
  VolumeSamplingParameters volume;
  /// Rotation partition: the search.
  RotationSearchParameters search;
};

class ShapeHistogram final : public DescriptorWithParameters<ShapeHistogramParameters> {
 public:
  ShapeHistogram(HistogramSampling sampling, HistogramPartition partition, ShapeHistogramParameters params = {});
  std::string_view name() const override { return name_; }
  std::string_view summary() const override;
  std::string_view citation() const override;
  Metric default_metric() const override { return Metric::L2; }
  /// Similarity; the rotation partition only about the up axis (its bins are about that axis).
  Invariance invariance() const override;
  HistogramSampling sampling() const { return sampling_; }
  HistogramPartition partition() const { return partition_; }
  /// Shells: shells values; spherical: shells x polar_bins x 2 polar_bins values, summing to 1
  /// (rotation: followed by the search data, see spherical_histogram_rotation.hpp).
  /// \throw NumericalError on a zero-area surface (surface) or a frame with no interior (volume).
  Eigen::VectorXd compute(const FrameContext& frame) const override;
  /// The rotation partition compares up to rotation about the up axis; the others by the metric.
  double distance(ConstVectorRef a, ConstVectorRef b) const override;
  void distances(const std::vector<ConstVectorRef>& a, const std::vector<ConstVectorRef>& b, double* out) const override;
  /// The rotation partition under L2: the DFT-magnitude bound (azimuth_rotation_search.hpp).
  bool has_distance_bound() const override;
  Eigen::VectorXd distance_bound_key(ConstVectorRef vector) const override;
  double distance_lower_bound(ConstVectorRef key_a, ConstVectorRef key_b) const override;
  Eigen::VectorXd neighbor_proxy(ConstVectorRef vector) const override;

 protected:
  /// Only the fields this variant uses: samples or volume, polar_bins and search where they apply.
  void declare(ParameterList& list, ShapeHistogramParameters& p) const override;
  /// The rotation search's rules (a coarse bin is a whole number of steps, ...).
  void check(const ShapeHistogramParameters& p) const override;

 private:
  HistogramSampling sampling_;
  HistogramPartition partition_;
  std::string name_;
};

}  // namespace seqsim
