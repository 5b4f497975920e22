#pragma once
/// \file
/// Mean-value interpolation of vertex values of a closed triangle mesh at arbitrary points in
/// space: Ju, Schaefer, Warren, "Mean value coordinates for closed triangular meshes", SIGGRAPH
/// 2005, section 3.3 and its pseudo-code (figure 4), which the template paper (section 6.3) uses
/// to map a model's feature function to a template's vertices.
///
/// The coordinates are defined everywhere in space (inside and outside the mesh), form a
/// partition of unity and have linear precision: a linear function of x, y, z given at the
/// vertices is reproduced exactly at every point (up to rounding).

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
};

/// Mean-value interpolants of the columns of \p values at \p points.
/// \param mesh closed, consistently oriented (either winding); \param values #V x k;
/// \param points #P x 3. \return #P x k. Cost O(#P (#V + #F)), parallel over points.
/// \throw NumericalError when a point gets zero total weight (an empty or degenerate mesh).
Eigen::MatrixXd mean_value_interpolate(const TriangleSoup& mesh, const Eigen::MatrixXd& values,
                                       const Vertices& points, const MeanValueOptions& options = {});

}  // namespace seqsim
