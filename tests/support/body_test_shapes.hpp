#pragma once
// Tubes and "bodies" for the shape diameter, centricity and pose-oblivious tests: closed tubes
// around a curve, a thick trunk narrowing into a thin limb that bends at an elbow.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "seqsim/geometry/primitives.hpp"
#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim::test {

/// Flips every face when the signed volume is negative, so builders need not care.
inline void orient_outward(TriangleSoup& mesh) {
  double volume = 0.0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    volume += Eigen::Vector3d(mesh.V.row(mesh.F(f, 0)))
                  .dot(Eigen::Vector3d(mesh.V.row(mesh.F(f, 1))).cross(Eigen::Vector3d(mesh.V.row(mesh.F(f, 2)))));
  if (volume < 0.0) mesh.F.col(1).swap(mesh.F.col(2));
}

/// A closed tube of radius radius(s) around a curve in the xz-plane, s in [0, 1] by arc length,
/// with flat caps: \p rings + 1 rings of \p segments vertices and two cap centres.
inline TriangleSoup tube(const std::function<Eigen::Vector3d(double)>& curve,
                         const std::function<double(double)>& radius, int rings, int segments) {
  constexpr double pi = 3.14159265358979323846;
  TriangleSoup mesh;
  mesh.V.resize((rings + 1) * segments + 2, 3);
  const Eigen::Vector3d binormal(0.0, 1.0, 0.0);
  for (int i = 0; i <= rings; ++i) {
    const double s = static_cast<double>(i) / rings;
    const double h = 1e-4;
    const Eigen::Vector3d tangent = (curve(std::min(1.0, s + h)) - curve(std::max(0.0, s - h))).normalized();
    const Eigen::Vector3d normal = binormal.cross(tangent);
    for (int j = 0; j < segments; ++j) {
      const double a = 2.0 * pi * j / segments;
      mesh.V.row(i * segments + j) = (curve(s) + radius(s) * (std::cos(a) * normal + std::sin(a) * binormal)).transpose();
    }
  }
  const int first = (rings + 1) * segments, last = first + 1;
  mesh.V.row(first) = curve(0.0).transpose();
  mesh.V.row(last) = curve(1.0).transpose();
  std::vector<Eigen::Vector3i> faces;
  auto at = [&](int i, int j) { return i * segments + (j % segments); };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      faces.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      faces.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  for (int j = 0; j < segments; ++j) {
    faces.emplace_back(first, at(0, j + 1), at(0, j));
    faces.emplace_back(last, at(rings, j), at(rings, j + 1));
  }
  mesh.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) mesh.F.row(static_cast<Eigen::Index>(f)) = faces[f].transpose();
  orient_outward(mesh);
  return mesh;
}

/// A "body": a thick trunk (s < 0.4) narrowing into a thin limb (s > 0.5) of radius \p limb,
/// length 3, lying along x; \p bend_degrees bends the limb at s = 0.7 around a circular "elbow"
/// of radius 0.4 (arc length preserved: the same body in another pose).
inline TriangleSoup limb_body(double limb, double bend_degrees, int rings = 120, int segments = 32) {
  constexpr double pi = 3.14159265358979323846;
  const double length = 3.0, elbow_at = 0.7 * length, elbow_radius = 0.4;
  const double bend = bend_degrees * pi / 180.0, elbow_length = elbow_radius * bend;
  auto curve = [=](double s) {
    const double x = s * length;
    if (x <= elbow_at || bend == 0.0) return Eigen::Vector3d(x, 0.0, 0.0);
    const double along = std::min(x - elbow_at, elbow_length), angle = along / elbow_radius;
    Eigen::Vector3d p(elbow_at + elbow_radius * std::sin(angle), 0.0, elbow_radius * (1.0 - std::cos(angle)));
    if (x - elbow_at > elbow_length) p += (x - elbow_at - elbow_length) * Eigen::Vector3d(std::cos(bend), 0.0, std::sin(bend));
    return p;
  };
  auto radius = [=](double s) {
    const double trunk = 0.35;
    if (s <= 0.4) return trunk;
    if (s >= 0.5) return limb;
    const double t = (s - 0.4) / 0.1;
    return trunk + (limb - trunk) * 0.5 * (1.0 - std::cos(pi * t));
  };
  return tube(curve, radius, rings, segments);
}

}  // namespace seqsim::test
