#include "seqsim/sequences/motions.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "seqsim/core/random.hpp"
#include "seqsim/sequences/humanoid.hpp"
#include "seqsim/sequences/motion_file.hpp"
#include "seqsim/sequences/sequence_files.hpp"

namespace seqsim {
namespace {

constexpr double pi = 3.14159265358979323846;
double radians(double degrees) { return degrees * pi / 180.0; }

// Rotations in the rest-pose axes (see Pose): +x points to the body's left, +y up, +z forward.
Eigen::Matrix3d about(const Eigen::Vector3d& axis, double degrees) {
  return Eigen::AngleAxisd(radians(degrees), axis.normalized()).toRotationMatrix();
}
Eigen::Matrix3d about_x(double degrees) { return about(Eigen::Vector3d::UnitX(), degrees); }
Eigen::Matrix3d about_y(double degrees) { return about(Eigen::Vector3d::UnitY(), degrees); }
Eigen::Matrix3d about_z(double degrees) { return about(Eigen::Vector3d::UnitZ(), degrees); }

enum class Side { left, right };
double lateral(Side side) { return side == Side::left ? 1.0 : -1.0; }

/// Hip flexion (thigh forward), abduction (thigh outward), knee flexion (shank back) and ankle
/// dorsiflexion (toes up), all in degrees.
void set_leg(Pose& pose, Side side, double hip_flexion, double hip_abduction, double knee_flexion,
             double ankle_dorsiflexion) {
  const bool left = side == Side::left;
  pose[left ? Joint::left_hip : Joint::right_hip] =
      about_x(-hip_flexion) * about_z(lateral(side) * hip_abduction);
  pose[left ? Joint::left_knee : Joint::right_knee] = about_x(std::max(knee_flexion, 0.0));
  pose[left ? Joint::left_ankle : Joint::right_ankle] = about_x(-ankle_dorsiflexion);
}

/// Arm forward swing, abduction from hanging straight down (the rest pose has
/// rest_arm_abduction_degrees) and elbow flexion (forearm forward), in degrees.
void set_arm(Pose& pose, Side side, double forward_swing, double abduction, double elbow_flexion) {
  const bool left = side == Side::left;
  pose[left ? Joint::left_shoulder : Joint::right_shoulder] =
      about_x(-forward_swing) * about_z(lateral(side) * (abduction - rest_arm_abduction_degrees));
  // The elbow hinge is perpendicular to the rest forearm and to the forward direction.
  const double a = radians(rest_arm_abduction_degrees);
  const Eigen::Vector3d forearm(lateral(side) * std::sin(a), -std::cos(a), 0.0);
  pose[left ? Joint::left_elbow : Joint::right_elbow] =
      about(forearm.cross(Eigen::Vector3d::UnitZ()), std::max(elbow_flexion, 0.0));
}

/// Trunk posture: forward lean split over spine and chest, counter-twist of the chest, and the
/// head turned back so it keeps looking along the heading.
void set_trunk(Pose& pose, double lean, double pelvis_twist, double chest_twist, double side_bend) {
  pose[Joint::spine] = about_x(0.5 * lean) * about_z(0.5 * side_bend);
  pose[Joint::chest] = about_x(0.5 * lean) * about_y(chest_twist - pelvis_twist) * about_z(0.5 * side_bend);
  pose[Joint::neck] = about_x(-0.3 * lean) * about_y(-0.5 * chest_twist);
  pose[Joint::head] = about_x(-0.3 * lean) * about_y(-0.5 * chest_twist) * about_z(-0.5 * side_bend);
}

Eigen::Matrix3d about_axis(int axis, double degrees) {
  return axis == 0 ? about_x(degrees) : axis == 1 ? about_y(degrees) : about_z(degrees);
}

/// The pose a motion file's channels describe (the curves that used to be C++ functions here are
/// sequences/motions/*.motion now, written the way the C++ was, so the poses are bit-identical).
MotionSample pose_from(const MotionChannels& c) {
  MotionSample s;
  for (const Side side : {Side::left, Side::right}) {
    const LimbAngles& limb = c.limbs[side == Side::left ? 0 : 1];
    set_leg(s.pose, side, limb.hip_flexion, limb.hip_abduction, limb.knee_flexion, limb.ankle_dorsiflexion);
    set_arm(s.pose, side, limb.arm_swing, limb.arm_abduction, limb.elbow_flexion);
  }
  set_trunk(s.pose, c.trunk_lean, c.pelvis_twist, c.chest_twist, c.side_bend);
  if (!c.pelvis.empty()) {
    Eigen::Matrix3d pelvis = about_axis(c.pelvis.front().axis, c.pelvis.front().degrees);
    for (std::size_t k = 1; k < c.pelvis.size(); ++k)
      pelvis = pelvis * about_axis(c.pelvis[k].axis, c.pelvis[k].degrees);
    s.pose[Joint::pelvis] = pelvis;
  }
  s.pose.root_offset = {c.root_x, 0.0, c.root_z};
  s.lift = c.lift;
  return s;
}

}  // namespace

std::vector<std::string> motion_names() { return built_in_names(SequenceKind::motion); }

std::string motion_description(const std::string& name_or_file) {
  return MotionDefinition(find_sequence_file(name_or_file, SequenceKind::motion)).description();
}

MotionVariation motion_variation(const std::string& motion, std::uint64_t seed) {
  MotionVariation v;
  if (seed == 0) return v;
  Rng rng(derive_seed(seed, 0, hash_name("sequences/motion/" + motion)));
  v.leg_amplitude = 0.9 + 0.2 * rng.uniform();
  v.arm_amplitude = 0.9 + 0.2 * rng.uniform();
  v.phase = 2.0 * pi * rng.uniform();
  v.lean_degrees = -2.0 + 4.0 * rng.uniform();
  v.path_scale = 0.9 + 0.2 * rng.uniform();
  return v;
}

Motion::Motion(const std::string& name_or_file, std::uint64_t seed, double height)
    : definition_(std::make_shared<const MotionDefinition>(find_sequence_file(name_or_file, SequenceKind::motion))),
      variation_(motion_variation(definition_->name(), seed)),
      height_(height) {}

const std::string& Motion::name() const { return definition_->name(); }

MotionSample Motion::sample(double t) const { return pose_from(definition_->evaluate(t, variation_, height_)); }

}  // namespace seqsim
