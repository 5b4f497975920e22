#pragma once
/// \file
/// What the shape histograms of Ankerst et al. count and how they partition space: weighted
/// samples of the surface or of the volume, frames of axes, shell and spherical-coordinate bins.
///
/// Ankerst, Kastenmueller, Kriegel, Seidl, "3D shape histograms for similarity search and
/// classification in spatial databases", SSD 1999; Huang, Hilton, Starck, "Shape similarity for 3D
/// video sequences of people", IJCV 2010, section 3.3 and 5.1.3.

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "seqsim/descriptors/descriptor.hpp"
#include "seqsim/descriptors/frame_context.hpp"

namespace seqsim {

/// Points with weights summing to one and their centre of mass.
struct WeightedPoints {
  Vertices points;          ///< #N by 3
  Eigen::VectorXd weights;  ///< #N, positive, summing to 1
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
};

/// \p samples area-weighted uniform random surface points, equal weights, drawn in fixed chunks
/// seeded by derive_seed(frame.seed(), 0, stream, chunk) (same points for any thread count);
/// centre = the exact area centroid of the surface. Area, not vertices: vertex density follows
/// the tessellation (captures are denser on faces and hands), area does not.
/// \throw NumericalError on a zero-area surface.
WeightedPoints surface_points(const FrameContext& frame, int samples, std::uint64_t stream);

/// The frame's one surface sample of \p samples points (surface_points with the stream
/// "surface-points"), drawn once per frame and count as a per-frame product: d1, d2, the surface
/// histograms and the spin image bin the same points instead of each drawing its own.
const WeightedPoints& shared_surface_points(const FrameContext& frame, int samples);

/// How the volume descriptors voxelize a frame (shared: descriptors with equal settings share one
/// voxelization per frame).
struct VolumeSamplingParameters {
  /// Voxels across the largest side of the run's first-frame bounding box (issue 4: 64).
  int voxels = 64;
  /// Samples per voxel and axis (VoxelizationOptions::subsamples). Not from the paper: with voxel
  /// centres alone (1) the 10 x 20 x 40 histogram of a crane frame moves by 0.018 in L2 when the
  /// frame moves by half a voxel, with 3 by 0.004 (docs/descriptors-volume.md, "Measured").
  int subsamples = 3;
  /// Extra wall thickness in voxels that seals holes (VoxelizationOptions::hole_closing); 0 seals
  /// holes up to about 1.7 voxels without filling any gap wider than that.
  double hole_closing = 0.0;
};
/// The volume sampling's declared fields (voxels, subsamples, hole_closing).
void describe(ParameterList& list, VolumeSamplingParameters& volume);

/// The frame's interior voxel centres (shared voxelization, see frame_volume.hpp) weighted by
/// their inside fraction; centre = their weighted mean, the centre of mass of the solid.
/// \throw NumericalError when the frame has no interior.
WeightedPoints volume_points(const FrameContext& frame, const VolumeSamplingParameters& volume);

/// The same points rigidly rotated about their centre by \p R (weights and centre kept).
WeightedPoints rotated_about_centre(const WeightedPoints& points, const Eigen::Matrix3d& R);

/// Axes of a spherical coordinate system: rows a, b, u, orthonormal and right-handed (a x b = u).
/// The polar angle is measured from u, the azimuth from a towards b, so a rotation by +t about u
/// adds t to every azimuth.
using SphericalAxes = Eigen::Matrix3d;

/// World axes with u = the up axis: (z, x, y) for y up, (x, y, z) for z up, (y, z, x) for x up.
SphericalAxes up_axes(Axis up_axis);

/// Principal axes of the points (weighted covariance about their centre): u = the first
/// (largest variance), a = the second, b = u x a (a proper rotation: a mirror image is not
/// aligned onto the original). Sign disambiguation: u and a point to the side of positive third
/// central moment (skewness) of the points projected on them. When two eigenvalues are (nearly)
/// equal or a skewness is (nearly) zero the axes are ambiguous, the weakness of PCA alignment the
/// temporal-sequence paper reports (5.1.3). \pre at least one point.
SphericalAxes principal_axes(const WeightedPoints& points);

/// principal_axes(shared_surface_points(frame, samples)), once per frame and count.
const SphericalAxes& shared_surface_axes(const FrameContext& frame, int samples);

/// Bins of a spherical-coordinate histogram: shells x polar bins x azimuth bins, equal widths
/// (radius over [0, outer_radius], the outermost shell also taking everything beyond as
/// Ankerst's outer shell is unbounded; polar angle over [0, pi]; azimuth over [0, 2 pi)).
struct SphericalGrid {
  int shells = 10;
  int polar_bins = 20;
  int azimuth_bins = 40;
  double outer_radius = 1.0;

  Eigen::Index size() const { return static_cast<Eigen::Index>(shells) * polar_bins * azimuth_bins; }
  /// Index of a bin in the histogram layout [shell][polar][azimuth] (azimuth fastest, so that one
  /// ring of constant shell and polar bin is contiguous).
  Eigen::Index index(int shell, int polar, int azimuth) const {
    return (static_cast<Eigen::Index>(shell) * polar_bins + polar) * azimuth_bins + azimuth;
  }
  /// Bin of offset \p d from the centre, in the frame \p axes. A point at the centre is in bin 0.
  /// The definition: shell of |p|, polar bin of acos(p_z / |p|), azimuth bin of atan2(p_y, p_x)
  /// in [0, 2 pi), with p = axes d. SphericalBinner finds the same bins faster.
  Eigen::Index bin(const Eigen::Vector3d& d, const SphericalAxes& axes) const;
};

/// SphericalGrid::bin without inverse trigonometric functions, for binning a million points:
/// the polar bin by comparing p_z / |p| with the cosines of the bin edges, the azimuth bin from
/// a cheap arctangent estimate corrected by the signs of cross products with the two edge
/// directions. Equal to SphericalGrid::bin except for points within rounding of a bin edge
/// (tested on random points).
class SphericalBinner {
 public:
  /// Points binned together, one per vector lane.
  static constexpr int lanes = 8;

  explicit SphericalBinner(const SphericalGrid& grid);
  /// Bin of \p p, an offset from the centre already in the histogram's axes.
  Eigen::Index bin(const Eigen::Vector3d& p) const;
  /// The bins of `lanes` offsets at once (coordinates x[l], y[l], z[l] in the histogram's axes),
  /// without branches on the values; bin() is this with one lane used, so the two agree.
  void bin_lanes(const double* x, const double* y, const double* z, Eigen::Index* out) const;

 private:
  SphericalGrid grid_;
  std::vector<double> polar_edges_;  ///< cos(k pi / polar_bins), k = 1 .. polar_bins - 1, decreasing
  /// For cell c of [-1, 1] cut into polar_cells equal cells: the edges at or above the cell's
  /// upper end, where the search for a z in the cell starts (usually the answer).
  std::vector<int> polar_start_;
  static constexpr int polar_cells = 1024;
  std::vector<double> edge_x_, edge_y_;  ///< azimuth edge k at angle 2 pi k / azimuth_bins, k = 0 .. azimuth_bins
};

/// Normalised spherical-coordinate histogram (sums to 1), layout SphericalGrid::index.
/// Deterministic: bins are found in parallel, weights summed in point order.
Eigen::VectorXd spherical_histogram(const WeightedPoints& points, const SphericalAxes& axes, const SphericalGrid& grid);

/// Normalised histogram of distances from the centre over \p shells equal shells of [0, outer],
/// the last shell also taking everything beyond.
Eigen::VectorXd shell_histogram(const WeightedPoints& points, double outer, int shells);

/// The bins of the spherical-coordinate histograms as parameters. Temporal-sequence paper 5.1.3:
/// Ns shells, Nb polar bins and 2 Nb azimuth bins (equal angular resolution, Nb = Nb_phi =
/// 0.5 Nb_theta), the adopted setting Ns = 10, Nb = 20.
struct SphericalBinParameters {
  /// Shells; paper 5.1.3: Ns = 10.
  int shells = 10;
  /// Polar bins Nb (the azimuth gets 2 Nb); paper 5.1.3: Nb = 20, i.e. 9 degree bins.
  int polar_bins = 20;
  /// Outer radius in units of L, the run's length unit, as for surface-shell (0.6 L holds a
  /// standing person about their centre of mass).
  double radius = 0.6;
};

/// The declared fields of \p bins: shells, polar_bins (with \p spherical only), radius.
void describe(ParameterList& list, SphericalBinParameters& bins, bool spherical);
/// The coarse grid of \p bins with its radius in world units (\p length = L).
SphericalGrid spherical_grid(const SphericalBinParameters& bins, double length);

/// Documentation of the `samples` parameter of every surface-sampled histogram.
inline constexpr const char* surface_samples_parameter_doc =
    "area-weighted random surface samples (as D2: temporal-sequence paper 5.1.1, N = 1 million)";
/// Citation of the shape-histogram descriptors.
inline constexpr const char* shape_histogram_citation =
    "Ankerst et al., 3D shape histograms, SSD 1999; Huang, Hilton, Starck, IJCV 2010, 3.3";

// ---------------------------------------------------------------------------------------------

}  // namespace seqsim
