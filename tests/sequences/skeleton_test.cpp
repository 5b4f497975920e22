#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "seqsim/sequences/humanoid.hpp"
#include "seqsim/sequences/skeleton.hpp"

using namespace seqsim;

namespace {

Eigen::Matrix3d about(const Eigen::Vector3d& axis, double radians) {
  return Eigen::AngleAxisd(radians, axis.normalized()).toRotationMatrix();
}

}  // namespace

TEST_CASE("Skeleton lists parents before children and names every joint") {
  CHECK(parent_joint(Joint::pelvis) == -1);
  for (int j = 1; j < joint_count; ++j) {
    CHECK(parent_joint(static_cast<Joint>(j)) >= 0);
    CHECK(parent_joint(static_cast<Joint>(j)) < j);
  }
  CHECK(joint_name(Joint::left_elbow) == "left_elbow");
  CHECK(parent_joint(Joint::left_wrist) == index(Joint::left_elbow));
}

TEST_CASE("The rest pose gives identity transforms") {
  const HumanoidModel model = make_humanoid("default", 1.7);
  for (const JointTransform& t : joint_transforms(model.joints, Pose())) {
    CHECK(t.rotation.isApprox(Eigen::Matrix3d::Identity()));
    CHECK(t.translation.norm() < 1e-12);
  }
}

TEST_CASE("Bending the elbow moves the forearm chain about the elbow and nothing else") {
  const HumanoidModel model = make_humanoid("default", 1.7);
  Pose pose;
  pose[Joint::left_elbow] = about(Eigen::Vector3d(1, 2, 3), 1.0);
  const auto transforms = joint_transforms(model.joints, pose);
  const Eigen::Vector3d elbow = model.joints[index(Joint::left_elbow)];
  const Eigen::Vector3d wrist = model.joints[index(Joint::left_wrist)];
  // The elbow stays, the wrist swings around it at the same distance.
  CHECK((transforms[index(Joint::left_elbow)](elbow) - elbow).norm() < 1e-12);
  const Eigen::Vector3d moved_wrist = transforms[index(Joint::left_wrist)](wrist);
  CHECK((moved_wrist - wrist).norm() > 0.05);
  CHECK((moved_wrist - elbow).norm() == Approx((wrist - elbow).norm()));
  for (Joint unaffected : {Joint::pelvis, Joint::chest, Joint::left_shoulder, Joint::right_wrist, Joint::left_ankle})
    CHECK(transforms[index(unaffected)].rotation.isApprox(Eigen::Matrix3d::Identity()));
}

TEST_CASE("Forward kinematics keeps every bone length in any pose") {
  const HumanoidModel model = make_humanoid("stocky", 1.6);
  Pose pose;
  for (int j = 0; j < joint_count; ++j) pose.rotations[j] = about(Eigen::Vector3d(j + 1.0, 2.0 - j, 0.5), 0.1 * j);
  pose.root_offset = {1.0, 0.2, -3.0};
  const auto transforms = joint_transforms(model.joints, pose);
  for (int j = 1; j < joint_count; ++j) {
    const int parent = parent_joint(static_cast<Joint>(j));
    // A joint's position is carried by its parent's transform (it is the bone's end point).
    const Eigen::Vector3d a = transforms[parent](model.joints[parent]);
    const Eigen::Vector3d b = transforms[parent](model.joints[j]);
    CHECK((b - a).norm() == Approx((model.joints[j] - model.joints[parent]).norm()));
    // And the child's own transform leaves its joint where the parent put it.
    CHECK((transforms[j](model.joints[j]) - b).norm() < 1e-12);
  }
  CHECK((transforms[0](model.joints[0]) - model.joints[0] - pose.root_offset).norm() < 1e-12);
}
