#pragma once
/// \file
/// Pose and scale normalisation of a frame before template mapping: centre of mass at the
/// origin, uniform scale to unit variance, rotation to the area-weighted principal axes.
///
/// "A versatile framework for shape description" (the template paper, ../shared/papers),
/// section 9.2: "All objects are normalized by shifting the origin to the center of mass,
/// uniform scaling to obtain unit variance, and rotating using Voronoi area weighted PCA"
/// (Vranic, Saupe; Paquet et al.). Here the moments are the exact surface integrals over the
/// triangles (the continuous form of area-weighted PCA, independent of the tessellation).

#include <Eigen/Core>

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

/// Each step can be switched off: a capture with a fixed volume may want no rotation.
struct NormalizationOptions {
  /// Translate the surface centre of mass to the origin (paper 9.2).
  bool centre = true;
  /// Scale uniformly so that the area-weighted mean of |p - c|^2 over the surface is 1, i.e. the
  /// sum of the three coordinate variances is 1 (paper 9.2 "unit variance"; the unit sphere is
  /// then left as it is).
  bool scale = true;
  /// Rotate so that the principal axes of the surface covariance (largest variance first) become
  /// x, y, z (paper 9.2). Sign rule: the first two axes point towards the positive third moment
  /// (skewness) of the surface along them; the third is their cross product, so the map is a
  /// proper rotation (a shape and its mirror image stay distinguishable). An axis whose third
  /// moment vanishes (a symmetric shape) keeps the eigen solver's sign.
  bool rotate = true;
};

/// p -> scale * rotation * (p - centre), as computed for one mesh.
struct FrameNormalization {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< rows: principal axes, det +1
  Eigen::Vector3d variances = Eigen::Vector3d::Zero();     ///< principal variances, decreasing (before scaling)
};

/// The normalisation of \p mesh. \throw NumericalError when the surface has zero area.
FrameNormalization frame_normalization(const TriangleSoup& mesh, const NormalizationOptions& options = {});

/// \p mesh with the normalisation applied (same faces).
TriangleSoup normalized(const TriangleSoup& mesh, const FrameNormalization& normalization);

/// Area-weighted surface moments: total area, centre of mass and the 3 x 3 covariance
/// (1/A) integral (p - c)(p - c)^T dA, exact for triangles: integral over a triangle of p p^T dA =
/// A/12 (sum_i v_i v_i^T + s s^T), s = v_1 + v_2 + v_3.
struct SurfaceMoments {
  double area = 0.0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};
SurfaceMoments surface_moments(const TriangleSoup& mesh);

}  // namespace seqsim
