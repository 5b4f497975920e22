#include "seqsim/sequences/motions.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/sequences/humanoid.hpp"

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

double positive(double x) { return std::max(x, 0.0); }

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

/// Gait phase of the left leg: cycles per sequence times 2 pi t, shifted by the variation.
double gait_phase(double t, double cycles, const MotionVariation& v) { return 2.0 * pi * cycles * t + v.phase; }

/// Running gait shared by run-circle and sprint; \p effort scales every amplitude from a jog
/// (1) to a sprint (about 1.4).
void set_running_limbs(Pose& pose, double phase, double effort, const MotionVariation& v) {
  for (const Side side : {Side::left, Side::right}) {
    const double p = side == Side::left ? phase : phase + pi;
    const double legs = v.leg_amplitude * effort, arms = v.arm_amplitude * effort;
    // The hip swings sinusoidally; the knee folds most early in the swing (p near 0, thigh
    // moving forward) and stays slightly bent in stance.
    const double hip = 12.0 * effort + 36.0 * legs * std::sin(p);
    const double knee = 18.0 + 78.0 * legs * std::pow(positive(std::cos(p + 0.5)), 1.5);
    const double ankle = 5.0 + 18.0 * legs * std::sin(p + 1.2);
    set_leg(pose, side, hip, 3.0, knee, ankle);
    // Arms counter-swing the legs; a runner's elbows stay bent near 90 degrees.
    set_arm(pose, side, -34.0 * arms * std::sin(p), 12.0, 80.0 + 12.0 * effort - 15.0 * std::sin(p));
  }
}

MotionSample run_circle(double t, const MotionVariation& v, double height) {
  constexpr double cycles = 8.0;  // strides over the one lap
  const double phase = gait_phase(t, cycles, v);
  MotionSample s;
  set_running_limbs(s.pose, phase, 1.0, v);
  set_trunk(s.pose, 8.0 + v.lean_degrees, -6.0 * std::sin(phase), 8.0 * std::sin(phase), 0.0);
  // One lap, counter-clockwise seen from above: the heading turns through 360 degrees and the
  // root runs along a circle of radius r, starting at the origin heading +z.
  const double heading = 2.0 * pi * t;
  const double radius = 1.5 * height * v.path_scale;
  s.pose[Joint::pelvis] = about_y(heading * 180.0 / pi) * about_z(-10.0) * about_y(-6.0 * std::sin(phase));
  s.pose.root_offset = {radius * (1.0 - std::cos(heading)), 0.0, radius * std::sin(heading)};
  s.lift = 0.03 * height * positive(std::sin(2.0 * phase - 0.6));
  return s;
}

MotionSample sprint(double t, const MotionVariation& v, double height) {
  constexpr double cycles = 10.0;
  const double phase = gait_phase(t, cycles, v);
  MotionSample s;
  set_running_limbs(s.pose, phase, 1.4, v);
  set_trunk(s.pose, 14.0 + v.lean_degrees, -8.0 * std::sin(phase), 10.0 * std::sin(phase), 0.0);
  s.pose[Joint::pelvis] = about_x(4.0) * about_y(-8.0 * std::sin(phase));
  const double stride = 2.4 * height * v.path_scale;  // metres per gait cycle (two steps)
  s.pose.root_offset = {0.0, 0.0, stride * cycles * t};
  s.lift = 0.05 * height * positive(std::sin(2.0 * phase - 0.6));
  return s;
}

MotionSample walk(double t, const MotionVariation& v, double height) {
  constexpr double cycles = 5.0;
  const double phase = gait_phase(t, cycles, v);
  MotionSample s;
  for (const Side side : {Side::left, Side::right}) {
    const double p = side == Side::left ? phase : phase + pi;
    const double legs = v.leg_amplitude, arms = v.arm_amplitude;
    const double hip = 8.0 + 22.0 * legs * std::sin(p);
    const double knee = 6.0 + 55.0 * legs * std::pow(positive(std::cos(p + 0.3)), 2.0) +
                        12.0 * legs * positive(std::cos(p - 2.6));  // swing fold, loading response
    set_leg(s.pose, side, hip, 1.0, knee, 10.0 * legs * std::sin(p + 1.0));
    set_arm(s.pose, side, -20.0 * arms * std::sin(p), 7.0, 18.0 - 8.0 * std::sin(p));
  }
  set_trunk(s.pose, 3.0 + v.lean_degrees, -5.0 * std::sin(phase), 4.0 * std::sin(phase), 0.0);
  s.pose[Joint::pelvis] = about_y(-5.0 * std::sin(phase)) * about_z(3.0 * std::sin(2.0 * phase));
  const double stride = 0.82 * height * v.path_scale;
  s.pose.root_offset = {0.0, 0.0, stride * cycles * t};
  return s;
}

/// Rock and roll: alternating high kicks, both arms swung wide and overhead in counter-phase,
/// hip sway and trunk twist, the dancer turning a quarter left and right and stepping sideways.
MotionSample dance(double t, const MotionVariation& v, double height) {
  constexpr double cycles = 6.0;
  const double phase = gait_phase(t, cycles, v);
  MotionSample s;
  for (const Side side : {Side::left, Side::right}) {
    const double p = side == Side::left ? phase : phase + pi;
    const double legs = v.leg_amplitude, arms = v.arm_amplitude;
    const double kick = std::pow(positive(std::sin(p)), 2.0);
    // The knee is bent while the kick rises and snaps straight at its top.
    const double knee = 15.0 + 90.0 * legs * positive(std::sin(p)) * positive(std::cos(p));
    set_leg(s.pose, side, 70.0 * legs * kick - 5.0, 4.0 + 10.0 * kick, knee, 20.0 * kick - 5.0);
    set_arm(s.pose, side, 45.0 * arms * std::sin(p + 0.5), 10.0 + 100.0 * arms * (0.5 + 0.5 * std::cos(p)),
            30.0 + 50.0 * (0.5 + 0.5 * std::sin(p)));
  }
  set_trunk(s.pose, 6.0 + v.lean_degrees - 10.0 * std::sin(phase) * std::sin(phase), -10.0 * std::sin(phase),
            20.0 * std::sin(phase), 12.0 * std::cos(phase));
  const double turn = 90.0 * std::sin(2.0 * pi * t);
  s.pose[Joint::pelvis] = about_y(turn) * about_z(8.0 * std::cos(phase)) * about_y(-10.0 * std::sin(phase));
  const double sway = 0.12 * height * v.path_scale;
  s.pose.root_offset = {sway * std::sin(2.0 * pi * 2.0 * t), 0.0, 0.5 * sway * std::sin(2.0 * pi * t)};
  s.lift = 0.02 * height * positive(std::sin(2.0 * phase));
  return s;
}

/// Vertical jumps in place: crouch with the arms swung back, take off swinging them overhead,
/// fly with pointed toes, land into a shallower crouch.
MotionSample jump(double t, const MotionVariation& v, double height) {
  constexpr double cycles = 4.0;
  const double phase = gait_phase(t, cycles, v) / (2.0 * pi);
  const double u = phase - std::floor(phase);  // position within one jump, [0, 1)
  constexpr double takeoff = 0.35, landing = 0.75;
  double crouch = 0.0, flight = 0.0;
  if (u < takeoff) crouch = std::sin(pi * u / takeoff);
  else if (u < landing) flight = (u - takeoff) / (landing - takeoff);
  else crouch = 0.6 * std::sin(pi * (u - landing) / (1.0 - landing));
  const double airborne = u >= takeoff && u < landing ? std::sin(pi * flight) : 0.0;

  MotionSample s;
  const double legs = v.leg_amplitude, arms = v.arm_amplitude;
  const double hip = 75.0 * legs * crouch + 10.0 * airborne;
  const double knee = 5.0 + 110.0 * legs * crouch + 15.0 * airborne;
  // Feet flat while crouching (shank tilt knee - hip compensated), toes pointed in the air.
  const double ankle = (knee - hip) * (1.0 - airborne) - 25.0 * airborne;
  // Arms go back with the crouch and are thrown up through the flight (both 0 at take-off).
  const double arm_swing = u < takeoff ? -50.0 * arms * crouch : 150.0 * arms * airborne;
  for (const Side side : {Side::left, Side::right}) {
    set_leg(s.pose, side, hip, 4.0, knee, ankle);
    set_arm(s.pose, side, arm_swing, 12.0 + 10.0 * airborne, 15.0 + 25.0 * crouch);
  }
  set_trunk(s.pose, 2.0 + v.lean_degrees + 30.0 * crouch, 0.0, 0.0, 0.0);
  s.lift = 0.3 * height / 1.7 * legs * v.path_scale * 4.0 * flight * (1.0 - flight);
  return s;
}

struct MotionEntry {
  const char* name;
  MotionSample (*curve)(double, const MotionVariation&, double);
  const char* description;
};

constexpr MotionEntry motion_table[] = {
    {"run-circle", run_circle, "jog 8 strides once around a circle (radius about 1.5 body heights), turning a full 360 degrees"},
    {"dance", dance, "rock and roll: alternating high kicks, wide overhead arm swings, hip sway, quarter turns"},
    {"sprint", sprint, "sprint 10 strides along a straight line, strong lean and arm drive"},
    {"walk", walk, "walk 5 strides along a straight line"},
    {"jump", jump, "4 vertical jumps in place with arm swing"},
};

const MotionEntry& find_motion(const std::string& name) {
  for (const MotionEntry& entry : motion_table)
    if (name == entry.name) return entry;
  std::string names;
  for (const MotionEntry& entry : motion_table) names += (names.empty() ? "" : ", ") + std::string(entry.name);
  throw OptionError("unknown motion '" + name + "' (valid: " + names + ")");
}

}  // namespace

std::vector<std::string> motion_names() {
  std::vector<std::string> names;
  for (const MotionEntry& entry : motion_table) names.emplace_back(entry.name);
  return names;
}

std::string motion_description(const std::string& name) { return find_motion(name).description; }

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

Motion::Motion(const std::string& name, std::uint64_t seed, double height)
    : name_(name), curve_(find_motion(name).curve), variation_(motion_variation(name, seed)), height_(height) {}

MotionSample Motion::sample(double t) const { return curve_(t, variation_, height_); }

}  // namespace seqsim
