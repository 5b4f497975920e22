#pragma once
// Shapes for the template-family tests: closed, with distinct principal axes and non-zero
// skewness along the first two (so that the normalisation's sign rule has something to go by).

#include <cmath>
#include <string>
#include <vector>

#include "seqsim/geometry/primitives.hpp"
#include "test_support.hpp"
#include "volume_test_shapes.hpp"

namespace seqsim::test {

/// A star-shaped blob: an icosphere stretched and pushed out on one side.
inline TriangleSoup template_blob() {
  TriangleSoup mesh = icosphere(3);
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) {
    const Eigen::RowVector3d p = mesh.V.row(i);
    const double r = 1.0 + 0.3 * std::max(0.0, p.x()) + 0.15 * p.y() * p.y() + 0.1 * p.z() * p.z() * p.z() + 0.08 * p.y();
    mesh.V.row(i) = Eigen::RowVector3d(1.6 * p.x(), 1.0 * p.y(), 0.7 * p.z()) * r;
  }
  return mesh;
}

/// A torus thickened and bent on one side.
inline TriangleSoup template_bent_torus() {
  TriangleSoup mesh = torus(1.0, 0.35, 48, 24);
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) {
    Eigen::RowVector3d p = mesh.V.row(i);
    p.z() += 0.25 * std::max(0.0, p.x()) * std::max(0.0, p.x()) + 0.05 * p.y();
    p.x() *= 1.3;
    mesh.V.row(i) = p;
  }
  return mesh;
}

inline std::vector<NamedShape> asymmetric_template_shapes() {
  return {{"blob", template_blob()}, {"bent torus", template_bent_torus()}, {"tripod", tripod_in_general_position()}};
}

}  // namespace seqsim::test
