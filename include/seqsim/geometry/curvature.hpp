#pragma once
/// \file
/// Per-vertex principal curvatures from the curvature tensor: Rusinkiewicz, "Estimating
/// curvatures and their derivatives on triangle meshes", 3DPVT 2004 (per-face second fundamental
/// form by least squares on the normal differences along the edges, then per vertex, with the
/// face tensors rotated into each vertex's tangent plane and weighted by Voronoi corner areas).
///
/// Sign: convex is positive for outward normals (a sphere of radius R gives k1 = k2 = H = 1/R).
/// Normals come from the face winding; when a closed mesh (no boundary edge) has a negative
/// signed volume (it is wound inwards) every normal is flipped first, so the sign does not depend
/// on the winding. An open surface has no inside: its face winding decides, the same in every
/// frame of a capture that shares its triangles.

#include <Eigen/Core>

#include "seqsim/geometry/signed_volume.hpp"  // the orientation check, for callers too
#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

struct CurvatureOptions {
  /// Flip the normals of a closed mesh whose signed volume is negative (see the file comment).
  bool orient_outward = true;
};

struct PrincipalCurvatures {
  Eigen::VectorXd k1;    ///< #V maximum principal curvature
  Eigen::VectorXd k2;    ///< #V minimum principal curvature (k2 <= k1)
  Eigen::VectorXd mean;  ///< #V mean curvature H = (k1 + k2) / 2
  Vertices direction1;   ///< #V x 3 unit principal direction of k1
  Vertices direction2;   ///< #V x 3 unit principal direction of k2
  Vertices normals;      ///< #V x 3 unit vertex normals used (outward after orientation)
  bool flipped = false;  ///< the normals were flipped (negative signed volume)
  /// Vertices with no face of positive area: curvature 0, normal 0.
  Eigen::Index vertices_without_faces = 0;
  /// Faces skipped (zero area or a singular least-squares system).
  Eigen::Index skipped_faces = 0;
};

/// Principal curvatures of \p mesh at its vertices.
/// \throw NumericalError when a face index is out of range.
PrincipalCurvatures principal_curvatures(const TriangleSoup& mesh, const CurvatureOptions& options = {});

}  // namespace seqsim
