#include "seqsim/sequences/skeleton.hpp"

namespace seqsim {
namespace {

constexpr std::array<int, joint_count> parents = {
    -1,                                       // pelvis
    index(Joint::pelvis),                     // spine
    index(Joint::spine),                      // chest
    index(Joint::chest),                      // neck
    index(Joint::neck),                       // head
    index(Joint::chest),                      // left_shoulder
    index(Joint::left_shoulder),              // left_elbow
    index(Joint::left_elbow),                 // left_wrist
    index(Joint::chest),                      // right_shoulder
    index(Joint::right_shoulder),             // right_elbow
    index(Joint::right_elbow),                // right_wrist
    index(Joint::pelvis),                     // left_hip
    index(Joint::left_hip),                   // left_knee
    index(Joint::left_knee),                  // left_ankle
    index(Joint::pelvis),                     // right_hip
    index(Joint::right_hip),                  // right_knee
    index(Joint::right_knee),                 // right_ankle
};

constexpr std::array<std::string_view, joint_count> names = {
    "pelvis",     "spine",          "chest",       "neck",        "head",     "left_shoulder",
    "left_elbow", "left_wrist",     "right_shoulder", "right_elbow", "right_wrist", "left_hip",
    "left_knee",  "left_ankle",     "right_hip",   "right_knee",  "right_ankle"};

}  // namespace

int parent_joint(Joint joint) { return parents[static_cast<std::size_t>(index(joint))]; }

std::string_view joint_name(Joint joint) { return names[static_cast<std::size_t>(index(joint))]; }

Pose::Pose() { rotations.fill(Eigen::Matrix3d::Identity()); }

std::array<JointTransform, joint_count> joint_transforms(const JointPositions& rest, const Pose& pose) {
  std::array<JointTransform, joint_count> global;
  for (int j = 0; j < joint_count; ++j) {
    // Local transform: rotate about the joint's own rest position.
    JointTransform local;
    local.rotation = pose.rotations[static_cast<std::size_t>(j)];
    local.translation = rest[static_cast<std::size_t>(j)] - local.rotation * rest[static_cast<std::size_t>(j)];
    const int parent = parents[static_cast<std::size_t>(j)];
    if (parent < 0) {
      local.translation += pose.root_offset;
      global[static_cast<std::size_t>(j)] = local;
    } else {
      const JointTransform& up = global[static_cast<std::size_t>(parent)];
      global[static_cast<std::size_t>(j)] = {up.rotation * local.rotation, up.rotation * local.translation + up.translation};
    }
  }
  return global;
}

}  // namespace seqsim
