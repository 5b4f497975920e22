#include "seqsim/sequences/implicit_primitives.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace seqsim {

double signed_distance(const RoundCone& cone, const Eigen::Vector3d& p) {
  // Quilez's formulation: one square root, three regions (sphere a, sphere b, the cone side).
  const Eigen::Vector3d ba = cone.b - cone.a;
  const double l2 = ba.squaredNorm();
  // Coincident centres: a sphere (the formula below divides by the length).
  if (l2 < 1e-24) return (p - cone.a).norm() - std::max(cone.radius_a, cone.radius_b);
  const double rr = cone.radius_a - cone.radius_b;
  const double a2 = l2 - rr * rr;
  const double il2 = 1.0 / l2;
  const Eigen::Vector3d pa = p - cone.a;
  const double y = pa.dot(ba);
  const double z = y - l2;
  const double x2 = (pa * l2 - ba * y).squaredNorm();
  const double y2 = y * y * l2;
  const double z2 = z * z * l2;
  const double k = (rr > 0 ? 1.0 : rr < 0 ? -1.0 : 0.0) * rr * rr * x2;
  if ((z > 0 ? 1.0 : z < 0 ? -1.0 : 0.0) * a2 * z2 > k) return std::sqrt(x2 + z2) * il2 - cone.radius_b;
  if ((y > 0 ? 1.0 : y < 0 ? -1.0 : 0.0) * a2 * y2 < k) return std::sqrt(x2 + y2) * il2 - cone.radius_a;
  return (std::sqrt(x2 * a2 * il2) + y * rr) * il2 - cone.radius_a;
}

double smooth_min(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

Eigen::AlignedBox3d bounding_box(const RoundCone& cone) {
  Eigen::AlignedBox3d box(cone.a - Eigen::Vector3d::Constant(cone.radius_a),
                          cone.a + Eigen::Vector3d::Constant(cone.radius_a));
  box.extend(cone.b - Eigen::Vector3d::Constant(cone.radius_b));
  box.extend(cone.b + Eigen::Vector3d::Constant(cone.radius_b));
  return box;
}

}  // namespace seqsim
