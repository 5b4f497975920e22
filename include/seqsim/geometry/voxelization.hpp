#pragma once
/// \file
/// The interior of a triangle mesh as weighted voxel samples: exact unsigned distances to the
/// surface in a narrow band (unsigned_distance_band) and a flood fill from outside for the sign.
///
/// Robust interior (the method of OpenVDB's own signed conversion, with a hole-closing radius):
///  1. The wall: every voxel whose centre lies within r = (sqrt(3)/2 + hole_closing) voxels of the
///     surface. With hole_closing = 0 these are all the voxels the surface passes through, which
///     separate inside from outside for any closed surface.
///  2. The exterior: voxels reached from the border of the grid without crossing the wall
///     (6-connected flood fill). Nothing here looks at triangle orientation, so inconsistently
///     oriented faces, several or overlapping components and self-intersections give the interior
///     of the union; a hole narrower than about 2 r is sealed by the wall.
///  3. Wall voxels are then inside when S(x) = min_e (|x - e| - d(e)) over exterior voxels e
///     (d = unsigned distance to the surface) is positive. S < 0 only if x lies in a ball about an
///     exterior voxel free of surface (so x is outside), and S is the signed distance to the
///     surface where the closest exterior voxel lies along the normal: the wall is peeled back to
///     the surface itself, while a sealed hole stays closed near its rim plane (a dent of at most
///     r there).
/// The cost of hole_closing > 0 is that gaps narrower than about 2 r between surfaces that face
/// each other (legs that nearly touch) are filled too.
/// A frame whose exterior still floods the inside (a larger hole, an open surface) has no interior
/// on most of its surface (VolumeSamples::enclosing_fraction), and voxelize_interior() then
/// throws instead of returning an empty or nearly empty volume.

#include <Eigen/Core>
#include <vector>

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

/// Weighted samples of the solid inside a surface: the voxels, each sampled at subsamples^3
/// points of a finer grid and weighted by the inside fraction of its sub-voxel.
struct VolumeSamples {
  /// #N by 3 world positions. Voxel (i, j, k) is centred at voxel_size (i, j, k); its samples sit
  /// at voxel_size ((i, j, k) + ((a, b, c) + 1/2) / subsamples - 1/2), a, b, c < subsamples.
  Vertices points;
  /// #N inside fractions in (0, 1] of the samples' sub-voxels: clamp(1/2 - s phi / voxel_size, 0, 1),
  /// s = subsamples and phi the signed distance to the surface (negative inside), trilinearly
  /// interpolated between voxel centres. This partial-volume weight is exact for a plane parallel
  /// to a voxel face and makes the volume error second order in the voxel size, where counting
  /// whole voxels errs by up to area x voxel size x sqrt(3)/2.
  Eigen::VectorXd weights;
  double voxel_size = 0.0;
  int subsamples = 1;
  /// Voxels wholly inside (centre at least half a voxel deep).
  Eigen::Index inside_voxels = 0;
  /// Fraction of the voxels on the surface that have a wholly inside voxel next to them: about 1
  /// for a closed surface, about 0 where the outside has flooded in.
  double enclosing_fraction = 0.0;

  /// Enclosed volume: sum of weights x (voxel_size / subsamples)^3.
  double volume() const;
  /// Weighted mean of the samples (the centre of mass of the solid). \pre non-empty.
  Eigen::Vector3d centroid() const;
};

struct VoxelizationOptions {
  /// Cube side in world units. \pre positive.
  double voxel_size = 0.0;
  /// Extra wall thickness h in voxels that seals holes up to about 2 (h + 0.87) voxels wide (and
  /// fills gaps as narrow); 0 seals holes up to about 1.7 voxels, as OpenVDB's signed conversion.
  double hole_closing = 0.0;
  /// Samples per voxel and axis (subsamples^3 per voxel). With 1 each voxel is one sample at its
  /// centre; more samples spread each voxel's mass over its extent, so that bins smaller than a
  /// voxel (spherical bins near the centre and the polar axis) no longer gain or lose whole voxels
  /// when the shape moves by a fraction of a voxel.
  int subsamples = 1;
  /// A frame fails unless at least this fraction of its surface voxels have a wholly inside
  /// voxel next to them. Closed captures measure 0.89 (elephant-gallop, thin trunk and ears) to
  /// 0.99 (crane); a crane frame with half its faces removed keeps a few sealed pockets inside
  /// (33 voxels) but measures 0.20.
  double min_enclosing_fraction = 0.5;
  /// Largest frame accepted, in voxels across its largest side.
  int max_voxels_across = 2048;
  /// Largest dense work grid accepted, in voxels.
  long max_grid_voxels = 1L << 26;
};

/// A dense grid of voxel centres: voxel (i, j, k) is centred at voxel_size (origin + (i, j, k)),
/// and stored at (k size.y + j) size.x + i (x fastest).
struct VoxelGrid {
  double voxel_size = 1.0;
  Eigen::Vector3i origin = Eigen::Vector3i::Zero();
  Eigen::Vector3i size = Eigen::Vector3i::Zero();
};

/// Unsigned distance, in voxels, from every voxel centre of \p grid to the nearest triangle of
/// \p mesh where it is below \p band, and \p band elsewhere: the exact point-to-triangle
/// distance (computed in single precision in coordinates relative to the grid: about 1e-5 voxel
/// at 64 voxels across, 1e-4 at 2048), of every triangle within band of the voxel. Each triangle
/// is measured against the voxels within band of its bounding sphere and of its plane, sixteen
/// voxels of a row at once; a sliver narrower than 1e-6 of its longest edge by its edges alone.
/// Deterministic (a minimum does not depend on the order). \pre band > 0.
std::vector<float> unsigned_distance_band(const TriangleSoup& mesh, const VoxelGrid& grid, float band);

/// Voxelizes the interior of \p mesh on a grid of cubes aligned with the world axes.
/// Deterministic: the same mesh gives the same samples in the same order on any thread count.
/// \throw NumericalError when no voxel is wholly inside or less than min_enclosing_fraction of
///        the surface encloses any (an open surface, a hole wider than the hole-closing radius
///        allows, a shape thinner than a voxel, no faces) or when the frame is too large for the voxel size
///        (it is much larger than the frame the run's voxel size was chosen for).
VolumeSamples voxelize_interior(const TriangleSoup& mesh, const VoxelizationOptions& options);

}  // namespace seqsim
