#pragma once
/// \file
/// The synthetic humanoid's skeleton: 17 articulated joints, a pose as joint rotations, and
/// forward kinematics from a pose to the rigid transform of every joint.

#include <Eigen/Core>
#include <array>
#include <string_view>

namespace seqsim {

/// Articulated joints, every parent listed before its children. A joint's rotation moves the
/// body part attached to it (the shoulder moves the upper arm, the ankle the foot). The body
/// faces +z with its left side towards +x and +y up.
enum class Joint : int {
  pelvis,  ///< root: the hips and lower trunk, carries the global position and heading
  spine,   ///< abdomen
  chest,   ///< rib cage and shoulder girdle
  neck,
  head,
  left_shoulder,  ///< upper arm
  left_elbow,     ///< forearm
  left_wrist,     ///< hand
  right_shoulder,
  right_elbow,
  right_wrist,
  left_hip,  ///< thigh
  left_knee,  ///< shank
  left_ankle,  ///< foot
  right_hip,
  right_knee,
  right_ankle,
};
inline constexpr int joint_count = 17;

constexpr int index(Joint joint) { return static_cast<int>(joint); }

/// Parent joint, -1 for the pelvis.
int parent_joint(Joint joint);
/// Lower-case name with underscores ("left_elbow").
std::string_view joint_name(Joint joint);

/// Positions of the joints in the rest pose (world coordinates, metres).
using JointPositions = std::array<Eigen::Vector3d, joint_count>;

/// A body posture: each joint's rotation relative to its rest orientation, expressed in the
/// rest-pose axes of that joint (which are the world axes, since the rest pose has no rotation),
/// and the displacement of the pelvis from its rest position.
struct Pose {
  std::array<Eigen::Matrix3d, joint_count> rotations;
  Eigen::Vector3d root_offset = Eigen::Vector3d::Zero();

  /// The rest pose: every rotation the identity, no displacement.
  Pose();
  Eigen::Matrix3d& operator[](Joint joint) { return rotations[index(joint)]; }
  const Eigen::Matrix3d& operator[](Joint joint) const { return rotations[index(joint)]; }
};

/// A joint's rigid motion from the rest pose to a pose, p -> rotation p + translation (what
/// forward kinematics gives per joint and skinning blends).
struct JointTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d operator()(const Eigen::Vector3d& p) const { return rotation * p + translation; }
};

/// Forward kinematics: for every joint, the transform that takes a rest-pose point rigidly
/// attached to that joint to its posed position. The chain is rotated about each joint's
/// rest position: G_j = G_parent(j) * T(r_j) * R_j * T(-r_j), with the pelvis translated by
/// the pose's root offset.
std::array<JointTransform, joint_count> joint_transforms(const JointPositions& rest, const Pose& pose);

}  // namespace seqsim
