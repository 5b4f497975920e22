#pragma once
// Shapes for the volume / spherical-histogram tests: unions of boxes and spheres built in code.

#include <Eigen/Geometry>
#include <initializer_list>

#include "seqsim/geometry/primitives.hpp"
#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim::test {

/// All triangles of several meshes in one soup (the components may overlap).
inline TriangleSoup merged(std::initializer_list<TriangleSoup> parts) {
  TriangleSoup out;
  Eigen::Index vertices = 0, faces = 0;
  for (const TriangleSoup& part : parts) vertices += part.V.rows(), faces += part.F.rows();
  out.V.resize(vertices, 3);
  out.F.resize(faces, 3);
  Eigen::Index v = 0, f = 0;
  for (const TriangleSoup& part : parts) {
    out.V.middleRows(v, part.V.rows()) = part.V;
    out.F.middleRows(f, part.F.rows()) = part.F.array() + static_cast<int>(v);
    v += part.V.rows();
    f += part.F.rows();
  }
  return out;
}

inline TriangleSoup translated(const TriangleSoup& mesh, const Eigen::Vector3d& t) {
  return transformed(mesh, Eigen::Matrix3d::Identity(), t);
}

/// A chiral "tripod": a central cube and three arms of different lengths along +x, +y (up) and
/// +z, each a separate overlapping box. No rotation maps it onto its mirror image, its principal
/// axes are distinct and its skewness along them is clearly non-zero.
inline TriangleSoup tripod(double up_arm = 1.6) {
  const double t = 0.25;
  return merged({box(Eigen::Vector3d(t * 1.4, t * 1.4, t * 1.4), 4),
                 translated(box(Eigen::Vector3d(1.0, t, t), 8), Eigen::Vector3d(0.5, 0.0, 0.0)),
                 translated(box(Eigen::Vector3d(t, up_arm, t), 8), Eigen::Vector3d(0.0, up_arm / 2, 0.0)),
                 translated(box(Eigen::Vector3d(t, t, 0.7), 8), Eigen::Vector3d(0.0, 0.0, 0.35))});
}

/// The tripod in general position: turned off the axes (by 0.5 rad about (1, 2, 3)), so that its
/// arms do not lie on bin boundaries of the spherical histograms, whose azimuth and polar bins
/// start on the world axes. (An arm on a boundary puts half its mass on each side, and any
/// perturbation moves it across: a worst case, not a typical one.)
inline TriangleSoup tripod_in_general_position(double up_arm = 1.6) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5, Eigen::Vector3d(1.0, 2.0, 3.0).normalized()).toRotationMatrix();
  return transformed(tripod(up_arm), R, Eigen::Vector3d(0.05, -0.1, 0.2));
}

/// Rotation by \p degrees about world axis \p axis (0 = x, 1 = y, 2 = z).
inline Eigen::Matrix3d rotation_about(int axis, double degrees) {
  return Eigen::AngleAxisd(degrees * M_PI / 180.0, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

}  // namespace seqsim::test
