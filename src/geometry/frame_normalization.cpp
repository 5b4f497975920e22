#include "seqsim/geometry/frame_normalization.hpp"

#include <Eigen/Geometry>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "seqsim/core/error.hpp"

namespace seqsim {

SurfaceMoments surface_moments(const TriangleSoup& mesh) {
  SurfaceMoments m;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)).transpose();
    const Eigen::Vector3d b = mesh.V.row(mesh.F(f, 1)).transpose();
    const Eigen::Vector3d c = mesh.V.row(mesh.F(f, 2)).transpose();
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const Eigen::Vector3d s = a + b + c;
    m.area += area;
    first += area / 3.0 * s;
    second += area / 12.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  if (!(m.area > 0.0)) return m;
  m.centre = first / m.area;
  m.covariance = second / m.area - m.centre * m.centre.transpose();
  return m;
}

namespace {

/// Integral over the surface of ((p - c) . axis)^3 dA, exact for triangles: the cube of a linear
/// function x over a triangle integrates to A/10 (sum x_i^3 + sum_{i != j} x_i^2 x_j + x_1 x_2 x_3).
double third_moment(const TriangleSoup& mesh, const Eigen::Vector3d& centre, const Eigen::Vector3d& axis) {
  double total = 0.0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)).transpose();
    const Eigen::Vector3d b = mesh.V.row(mesh.F(f, 1)).transpose();
    const Eigen::Vector3d c = mesh.V.row(mesh.F(f, 2)).transpose();
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const double x = (a - centre).dot(axis), y = (b - centre).dot(axis), z = (c - centre).dot(axis);
    const double cubes = x * x * x + y * y * y + z * z * z;
    const double mixed = x * x * (y + z) + y * y * (x + z) + z * z * (x + y);
    total += area / 10.0 * (cubes + mixed + x * y * z);
  }
  return total;
}

}  // namespace

FrameNormalization frame_normalization(const TriangleSoup& mesh, const NormalizationOptions& options) {
  const SurfaceMoments m = surface_moments(mesh);
  if (!(m.area > 0.0)) throw NumericalError("normalisation: the surface has zero area");
  FrameNormalization n;
  n.centre = options.centre ? m.centre : Eigen::Vector3d::Zero();
  // Second moments about the point used as the origin (the centre of mass unless centring is off).
  const Eigen::Vector3d offset = m.centre - n.centre;
  const Eigen::Matrix3d about_origin = m.covariance + offset * offset.transpose();
  if (options.scale) {
    const double variance = about_origin.trace();
    if (!(variance > 0.0)) throw NumericalError("normalisation: the surface has zero variance");
    n.scale = 1.0 / std::sqrt(variance);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(m.covariance);
  n.variances = solver.eigenvalues().reverse();
  if (options.rotate) {
    Eigen::Vector3d e0 = solver.eigenvectors().col(2), e1 = solver.eigenvectors().col(1);
    // Relative threshold: a third moment at rounding level means a symmetric shape.
    const double unit = std::pow(std::max(n.variances[0], 1e-300), 1.5) * m.area * 1e-9;
    if (third_moment(mesh, m.centre, e0) < -unit) e0 = -e0;
    if (third_moment(mesh, m.centre, e1) < -unit) e1 = -e1;
    n.rotation.row(0) = e0.transpose();
    n.rotation.row(1) = e1.transpose();
    n.rotation.row(2) = e0.cross(e1).transpose();
  }
  return n;
}

TriangleSoup normalized(const TriangleSoup& mesh, const FrameNormalization& n) {
  TriangleSoup out;
  out.F = mesh.F;
  out.V.resize(mesh.V.rows(), 3);
  const Eigen::Matrix3d M = n.scale * n.rotation;
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i)
    out.V.row(i) = (M * (mesh.V.row(i).transpose() - n.centre)).transpose();
  return out;
}

}  // namespace seqsim
