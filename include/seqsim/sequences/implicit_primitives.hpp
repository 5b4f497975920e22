#pragma once
/// \file
/// Signed distance functions of the shapes the synthetic humanoid is made of.

#include <Eigen/Geometry>

namespace seqsim {

/// Convex hull of two spheres (a "round cone", a capsule whose radius tapers linearly):
/// the limb and torso primitive; a == b gives a sphere. \pre a == b or |radius_a - radius_b| < |b - a|.
struct RoundCone {
  Eigen::Vector3d a;
  Eigen::Vector3d b;
  double radius_a = 0.0;
  double radius_b = 0.0;
};

/// Exact signed distance from \p p to the round cone (negative inside), after I. Quilez,
/// "Distance functions" (iquilezles.org, sdRoundCone, arbitrary orientation).
double signed_distance(const RoundCone& cone, const Eigen::Vector3d& p);

/// Polynomial smooth minimum with blend radius \p k (Quilez, "smooth minimum"): equals
/// min(a, b) where |a - b| >= k and undercuts it by at most k / 4, so unions of distance
/// fields blend into fillets instead of creases. 1-Lipschitz when a and b are.
double smooth_min(double a, double b, double k);

/// Axis-aligned bounds of the cone (the bounds of its two end spheres).
Eigen::AlignedBox3d bounding_box(const RoundCone& cone);

}  // namespace seqsim
