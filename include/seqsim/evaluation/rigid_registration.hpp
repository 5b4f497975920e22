#pragma once
/// \file
/// Least-squares rigid registration of two point sets with known correspondence.
///
/// Kabsch (1976), "A solution for the best rotation to relate two sets of vectors", and
/// Umeyama (1991), "Least-squares estimation of transformation parameters between two point
/// patterns", IEEE TPAMI 13(4), without the scale term. Used for the ground truth of the
/// temporal-sequence paper (Huang et al., "Shape similarity for 3D video sequences of
/// people", section 4.1): frames of one animated mesh are aligned through their vertices.

#include <Eigen/Core>

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

/// p -> rotation * p + translation, with rotation a proper rotation (det = +1).
struct RigidTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return rotation * p + translation; }
  /// The transform that undoes this one.
  RigidTransform inverse() const { return {rotation.transpose(), -(rotation.transpose() * translation)}; }
};

/// The proper rotation R maximising trace(R H) for the 3 x 3 cross-covariance
/// H = sum_i (a_i - a_mean)(b_i - b_mean)^T, i.e. the rotation of the least-squares fit a -> b.
/// A reflection that would fit better is replaced by the best rotation (Umeyama's sign
/// correction), so det(R) = +1 always.
Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& cross_covariance);

/// The rigid transform T minimising sum_i |T(source_i) - target_i|^2 (row i of \p source
/// corresponds to row i of \p target; #V by 3 each).
/// Degenerate inputs (all points collinear) get one of the equally good rotations.
/// \throw NumericalError when the sets are empty or differ in size.
RigidTransform kabsch(const Vertices& source, const Vertices& target);

}  // namespace seqsim
