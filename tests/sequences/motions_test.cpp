#include <catch2/catch.hpp>
#include <string>

#include "seqsim/core/error.hpp"
#include "seqsim/sequences/motions.hpp"

using namespace seqsim;

namespace {

double pose_difference(const Pose& a, const Pose& b) {
  double d = (a.root_offset - b.root_offset).norm();
  for (int j = 0; j < joint_count; ++j) d += (a.rotations[j] - b.rotations[j]).norm();
  return d;
}

}  // namespace

TEST_CASE("The five motions are listed and described") {
  const std::vector<std::string> names = motion_names();
  CHECK(names == std::vector<std::string>{"run-circle", "dance", "sprint", "walk", "jump"});
  for (const std::string& name : names) CHECK_FALSE(motion_description(name).empty());
}

TEST_CASE("Unknown motions are option errors listing the valid names") {
  try {
    Motion("moonwalk", 1, 1.7);
    FAIL("no exception");
  } catch (const OptionError& error) {
    const std::string message = error.what();
    CHECK(message.find("moonwalk") != std::string::npos);
    CHECK(message.find("run-circle, dance, sprint, walk, jump") != std::string::npos);
  }
}

TEST_CASE("Motion variation is a function of the seed and stays in its documented ranges") {
  CHECK(motion_variation("walk", 0).phase == 0.0);
  CHECK(motion_variation("walk", 0).leg_amplitude == 1.0);
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const MotionVariation v = motion_variation("run-circle", seed);
    CHECK(v.leg_amplitude >= 0.9);
    CHECK(v.leg_amplitude <= 1.1);
    CHECK(v.arm_amplitude >= 0.9);
    CHECK(v.arm_amplitude <= 1.1);
    CHECK(v.phase >= 0.0);
    CHECK(v.phase < 6.2832);
    CHECK(std::abs(v.lean_degrees) <= 2.0);
    CHECK(v.path_scale >= 0.9);
    CHECK(v.path_scale <= 1.1);
  }
  const MotionVariation a = motion_variation("dance", 7), b = motion_variation("dance", 7),
                        c = motion_variation("dance", 8);
  CHECK(a.phase == b.phase);
  CHECK(a.leg_amplitude == b.leg_amplitude);
  CHECK(a.phase != c.phase);
}

TEST_CASE("Motions move the joints and differ from each other") {
  for (const std::string& name : motion_names()) {
    INFO(name);
    const Motion motion(name, 1, 1.7);
    CHECK(pose_difference(motion.sample(0.0).pose, motion.sample(0.03).pose) > 0.05);
    CHECK(pose_difference(motion.sample(0.0).pose, Pose()) > 0.1);
    for (const std::string& other : motion_names())
      if (other != name) CHECK(pose_difference(motion.sample(0.1).pose, Motion(other, 1, 1.7).sample(0.1).pose) > 0.1);
    for (double t = 0.0; t < 1.0; t += 0.01) {
      CHECK(motion.sample(t).lift >= 0.0);
      for (const Eigen::Matrix3d& rotation : motion.sample(t).pose.rotations)
        CHECK((rotation.transpose() * rotation).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
    }
  }
}

TEST_CASE("Looping motions end where they start") {
  for (const std::string name : {"run-circle", "dance"}) {
    INFO(name);
    const Motion motion(name, 3, 1.7);
    CHECK(pose_difference(motion.sample(0.0).pose, motion.sample(1.0).pose) < 1e-9);
  }
  // Straight-line motions travel: sprint covers more ground than walk.
  const double sprint = Motion("sprint", 1, 1.7).sample(0.5).pose.root_offset.norm();
  const double walk = Motion("walk", 1, 1.7).sample(0.5).pose.root_offset.norm();
  CHECK(sprint > 2.0 * walk);
  CHECK(walk > 1.0);
}
