#pragma once
/// \file
/// Spherical-coordinate shape histograms compared up to rotation: the vector and distance of the
/// shape histograms `surface-spherical-rotation` (SHsr) and `volume-spherical-rotation` (SHvr, the
/// temporal-sequence paper's best descriptor); see shape_histogram_descriptor.hpp.
///
/// Ankerst, Kastenmueller, Kriegel, Seidl, "3D shape histograms for similarity search and
/// classification in spatial databases", SSD 1999; Huang, Hilton, Starck, "Shape similarity for 3D
/// video sequences of people", IJCV 2010, section 3.3 (fine histogram shifted in 1 degree steps,
/// re-binned, smallest L2 distance), 5.1.3 (Ns = 10, Nb = 20) and 5.3.
///
/// The spherical coordinates are taken about the centre of mass with the polar axis along the
/// run's up axis (--up, default y) and a fixed azimuth origin. Rotation about the up axis is a
/// cyclic shift of the azimuth bins, searched exactly by FFT (azimuth_rotation_search.hpp).
/// Optional tilts (tilt_max > 0) extend the search to small rotations of the up axis itself, the
/// paper's search "in phi": a shift of the polar bins is not a rotation of the shape (it would move
/// the points on both sides of the axis downwards at once), so the samples are instead rotated
/// about horizontal axes and binned once per tilt, and each tilt adds one FFT product per pair.
///
/// The descriptor vector: the coarse histogram first (shells x polar x azimuth, summing to 1:
/// the meaningful part of features.npy), then the per-frame search data (fine spectra and norms,
/// then the coarse spectra of each tilt). distance() is symmetric: the smaller of the searches
/// A against rotations of B and B against rotations of A (equal up to the 1-degree resolution).

#include "seqsim/descriptors/descriptor.hpp"
#include "seqsim/descriptors/shape_histogram.hpp"

namespace seqsim {

struct RotationSearchParameters {
  /// Shift resolution in degrees; paper 3.3: 1 degree. A coarse azimuth bin (180 / Nb degrees)
  /// must be a whole number of steps.
  double step = 1.0;
  /// Largest tilt of the up axis tried, in degrees; 0 = rotation about the up axis only (the
  /// paper's adopted comparison for people, who stay upright).
  double tilt_max = 0.0;
  /// Spacing of the tilts, in degrees, on a square grid of tilt directions within tilt_max (not
  /// from the paper, whose polar shifts are 1 degree: each tilt costs one more FFT per pair).
  double tilt_step = 5.0;
  /// The paper's loop over every shift (for comparison and benchmarks) instead of FFT; same minimum.
  bool brute_force = false;
};

/// Where each part sits in the descriptor vector of a rotation-searched histogram.
struct RotationHistogramLayout {
  int rings = 0;            ///< shells x polar bins
  int coarse_bins = 0;      ///< azimuth bins M = 2 Nb
  int fine_per_coarse = 0;  ///< f = (180 / Nb) / step
  int tilts = 1;            ///< query spectra stored (the untilted one first)
  Eigen::Index histogram_size = 0, target_offset = 0, target_size = 0, query_offset = 0, query_size = 0;
  Eigen::Index total_size() const { return query_offset + tilts * query_size; }
};
/// \pre the parameters validate.
RotationHistogramLayout rotation_layout(const SphericalBinParameters& bins, const RotationSearchParameters& search);

/// Rotations of the tilt search about the centre: the identity first, then tilts of the up axis
/// by (i, j) x tilt_step degrees towards the a and b axes of \p axes, for all integer i, j with
/// |(i, j)| tilt_step <= tilt_max.
std::vector<Eigen::Matrix3d> tilt_rotations(const RotationSearchParameters& search, const SphericalAxes& axes);

/// The descriptor vector of \p points (see the file comment). \p up_axis as RunReference::up_axis.
Eigen::VectorXd rotation_histogram_vector(const WeightedPoints& points, const SphericalBinParameters& bins,
                                          const RotationSearchParameters& search, double length, Axis up_axis);

/// Distance up to rotation between two such vectors: L2 by FFT (or by trying every shift when
/// search.brute_force); another \p metric is evaluated by trying every shift.
/// \throw NumericalError when a vector does not have the layout's size.
double rotation_histogram_distance(ConstVectorRef a, ConstVectorRef b,
                                   const SphericalBinParameters& bins, const RotationSearchParameters& search,
                                   Metric metric);

/// rotation_histogram_distance(a[i], b[j], ...) for every i, j into out[i * b.size() + j], the
/// same numbers bit for bit; L2 by FFT measures the pairs together
/// (AzimuthRotationSearch::min_squared_distances), any other case one pair at a time.
/// \throw NumericalError when a vector does not have the layout's size.
void rotation_histogram_distances(const std::vector<ConstVectorRef>& a, const std::vector<ConstVectorRef>& b,
                                  const SphericalBinParameters& bins, const RotationSearchParameters& search,
                                  Metric metric, double* out);

/// The bound key of such a vector (AzimuthRotationSearch::make_bound_key over its queries).
/// \throw NumericalError when the vector does not have the layout's size.
Eigen::VectorXd rotation_histogram_bound_key(ConstVectorRef vector, const SphericalBinParameters& bins,
                                             const RotationSearchParameters& search);
/// A lower bound of the L2 rotation_histogram_distance() of two vectors, from their bound keys.
double rotation_histogram_lower_bound(ConstVectorRef key_a, ConstVectorRef key_b,
                                      const SphericalBinParameters& bins, const RotationSearchParameters& search);

/// The search's declared fields (each with its own range).
void describe(ParameterList& list, RotationSearchParameters& search);
/// Rules between the search and the bins: a coarse azimuth bin is a whole number of steps; at
/// most 12 tilt steps. \throw OptionError.
void validate(const SphericalBinParameters& bins, const RotationSearchParameters& search);

}  // namespace seqsim
