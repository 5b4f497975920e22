#pragma once
/// \file
/// Mean-value interpolation of vertex values of a closed triangle mesh at arbitrary points in
/// space: Ju, Schaefer, Warren, "Mean value coordinates for closed triangular meshes", SIGGRAPH
/// 2005, section 3.3 and its pseudo-code (figure 4), which the template paper (section 6.3) uses
/// to map a model's feature function to a template's vertices.
///
/// The coordinates are defined everywhere in space (inside and outside the mesh), form a
/// partition of unity and have linear precision: a linear function of x, y, z given at the
/// vertices is reproduced exactly at every point (up to rounding) by the exact evaluation, and
/// within the far field's error by the default one.

#include <Eigen/Core>

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

struct MeanValueOptions {
  /// A point closer than epsilon x (its largest vertex distance) to a vertex takes the vertex's
  /// value; one whose triangle's half angle sum is within epsilon of pi lies on the triangle and
  /// takes the triangle's barycentric value (Ju et al.'s epsilon). Measured on a box with a
  /// linear function: 1e-10 gives errors of at most the point's distance to the surface (the
  /// snapping) and 1e-16 elsewhere; 1e-7 snapped points 1e-4 off a face (error 3e-5).
  double epsilon = 1e-10;
  /// Far field (opening ratio theta). The triangles sit in a bounding-volume hierarchy whose
  /// nodes carry moments of the mean-value kernel (f linear on each triangle); a node whose
  /// bounding radius is below theta times its distance from the point contributes through a
  /// second-order expansion of the kernel about its centre, the triangles of nearer leaves by Ju
  /// et al.'s formula (so vertices and points on triangles stay exact). Where the weights cancel
  /// (outside the surface) a point is summed again with theta reduced by the square root of the
  /// ratio of absolute to net weight over 2. 0: every triangle by the formula (exact, O(#F) per
  /// point). 0.4 (docs/descriptors-template.md): on crane and elephant-gallop frames at the
  /// template-sphere and first-frame template points, errors below 3e-4 of the range of the
  /// values (rms 4e-5) at 20 to 30 times the speed; on the test shapes below 6e-4 inside and near
  /// the surface, 6e-3 at points 1.5 to 10 sizes away. \pre 0 <= far_field < 1.
  double far_field = 0.4;
};

/// Mean-value interpolants of the columns of \p values at \p points.
/// \param mesh closed, consistently oriented (either winding); \param values #V x k;
/// \param points #P x 3. \return #P x k. Cost O(#F log #F + #P log #F) with the far field
/// (O(#P (#V + #F)) exact), parallel over points; each point's sum is sequential, so the result
/// does not depend on the number of threads.
/// \throw NumericalError when a point gets zero total weight (an empty or degenerate mesh).
Eigen::MatrixXd mean_value_interpolate(const TriangleSoup& mesh, const Eigen::MatrixXd& values,
                                       const Vertices& points, const MeanValueOptions& options = {});

}  // namespace seqsim
