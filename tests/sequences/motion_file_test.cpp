#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <string>

#include "seqsim/core/error.hpp"
#include "seqsim/sequences/motion_file.hpp"
#include "seqsim/sequences/motions.hpp"
#include "seqsim/sequences/sequence_files.hpp"
#include "test_support.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;

namespace {

constexpr double pi = 3.14159265358979323846;

/// Every limb channel set to a constant, for files that test something else.
const std::string still_limbs =
    "hip_flexion = 0\nhip_abduction = 0\nknee_flexion = 0\nankle_dorsiflexion = 0\n"
    "arm_swing = 0\narm_abduction = 40\nelbow_flexion = 0\n";

MotionDefinition parse(const std::string& text) { return MotionDefinition({"test", "test.motion", text, false}); }

/// The InputError that parsing \p text throws: "test.motion:LINE: ...".
std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& error) {
    CHECK(error.path() == "test.motion");
    return error.what();
  }
  FAIL("no InputError for:\n" << text);
  return {};
}

Eigen::Matrix3d about(const Eigen::Vector3d& axis, double degrees) {
  return Eigen::AngleAxisd(degrees * pi / 180.0, axis).toRotationMatrix();
}

bool same_bits(const MotionSample& a, const MotionSample& b) {
  for (int j = 0; j < joint_count; ++j)
    if (a.pose.rotations[j] != b.pose.rotations[j]) return false;
  return a.pose.root_offset == b.pose.root_offset && a.lift == b.lift;
}

}  // namespace

TEST_CASE("Every built-in motion file loads and describes itself") {
  CHECK(built_in_names(SequenceKind::motion) ==
        std::vector<std::string>{"run-circle", "dance", "sprint", "walk", "jump"});
  for (const std::string& name : motion_names()) {
    INFO(name);
    const SequenceFile file = find_sequence_file(name, SequenceKind::motion);
    CHECK(file.built_in);
    CHECK(file.path == "sequences/motions/" + name + ".motion (built in)");
    const MotionDefinition motion(file);
    CHECK(motion.name() == name);
    CHECK(motion.description() == motion_description(name));
    CHECK(motion.description().size() > 20);
    // Each built-in file is the one in the source tree, as it was when the library was built.
    CHECK(file.text == test::read_text(std::string(SEQSIM_SOURCE_DIR) + "/sequences/motions/" + name + ".motion"));
    const MotionChannels sample = motion.evaluate(0.1, MotionVariation{}, 1.7);
    if (name != "jump")  // the gaits move the sides in counter-phase; jump moves them together
      CHECK(sample.limbs[0].hip_flexion != sample.limbs[1].hip_flexion);
  }
}

TEST_CASE("The built-in motions give the poses of the C++ curves they replaced") {
  // Reference values printed (%.17g) from the C++ motion functions of motions.cpp before the
  // curves moved to sequences/motions/*.motion: seed 3, height 1.7, t = 0.37. Files written the
  // way the C++ was give the same bits; this checks the curves, portably, to 1e-12.
  struct Reference {
    const char* motion;
    double left_hip_00, left_hip_12, right_knee_11, pelvis_01, pelvis_20, root_x, root_z, lift;
  };
  const Reference references[] = {
      {"run-circle", 0.99862953475457383, 0.64191075787743923, 0.95105651629515353, -0.11887035747168792,
       -0.76939359266958818, 4.5041556256045689, 1.9491221898952262, 0.045365568214744655},
      {"dance", 0.9975640502598242, -0.087155742747658166, 0.66636444472343759, 0.05358314193732993,
       -0.92736332905237107, -0.20940502976726913, 0.076475755997529357, 0.022991604406500294},
      {"sprint", 0.99862953475457383, 0.72111420202675036, 0.95105651629515353, 0, 0.083005947947157238, 0,
       14.013439958225934, 0.053353832515664737},
      {"walk", 0.99984769515639127, 0.41651157359777258, 0.9926817239863418, -0.049557868271625456,
       0.070602059478435869, 0, 2.4683562767055567, 0},
      {"jump", 0.9975640502598242, 0.26938028071679992, 0.88360079297027772, 0, 0, 0, 0, 0},
  };
  for (const Reference& r : references) {
    INFO(r.motion);
    const MotionSample s = Motion(r.motion, 3, 1.7).sample(0.37);
    CHECK(s.pose[Joint::left_hip](0, 0) == Approx(r.left_hip_00).margin(1e-12));
    CHECK(s.pose[Joint::left_hip](1, 2) == Approx(r.left_hip_12).margin(1e-12));
    CHECK(s.pose[Joint::right_knee](1, 1) == Approx(r.right_knee_11).margin(1e-12));
    CHECK(s.pose[Joint::pelvis](0, 1) == Approx(r.pelvis_01).margin(1e-12));
    CHECK(s.pose[Joint::pelvis](2, 0) == Approx(r.pelvis_20).margin(1e-12));
    CHECK(s.pose.root_offset.x() == Approx(r.root_x).margin(1e-12));
    CHECK(s.pose.root_offset.z() == Approx(r.root_z).margin(1e-12));
    CHECK(s.lift == Approx(r.lift).margin(1e-12));
  }
}

TEST_CASE("A user's motion file: channels become the pose, per side, pelvis product in order") {
  const std::string dir = test::fresh_directory("motion-file");
  const std::string path = dir + "/wave.motion";
  test::write_text(path,
                   "# a test motion\n"
                   "description stands still and waves\n"
                   "cycles = 2\n"
                   "let wave = 30 * sin(phase)\n"
                   "hip_flexion = 10 * side   # left forward, right back\n"
                   "hip_abduction = 0\n"
                   "knee_flexion = 25\n"
                   "ankle_dorsiflexion = 0\n"
                   "arm_swing = 0\n"
                   "arm_abduction = select(side > 0, 90 + wave, 40)\n"
                   "elbow_flexion = -5          # negative counts as 0\n"
                   "pelvis = about_y(90) * about_x(10)\n"
                   "root_x = 0.5 * height * t\n"
                   "lift = 0.1\n");
  const Motion motion(path, 0, 2.0);
  CHECK(motion.name() == "wave");
  CHECK(motion_description(path) == "stands still and waves");
  const double t = 0.125;  // phase = 2 pi * 2 * 0.125 = pi / 2: wave = 30
  const MotionSample s = motion.sample(t);
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY();
  CHECK(s.pose[Joint::left_hip].isApprox(about(x, -10.0), 1e-12));
  CHECK(s.pose[Joint::right_hip].isApprox(about(x, 10.0), 1e-12));
  CHECK(s.pose[Joint::left_knee].isApprox(about(x, 25.0), 1e-12));
  CHECK(s.pose[Joint::left_elbow].isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  // The left arm raised 120 degrees from hanging (80 beyond the rest pose's 40), the right at rest.
  CHECK(s.pose[Joint::left_shoulder].isApprox(about(Eigen::Vector3d::UnitZ(), 80.0), 1e-12));
  CHECK(s.pose[Joint::right_shoulder].isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  CHECK(s.pose[Joint::pelvis].isApprox(about(y, 90.0) * about(x, 10.0), 1e-12));
  CHECK_FALSE(s.pose[Joint::pelvis].isApprox(about(x, 10.0) * about(y, 90.0), 1e-3));
  CHECK(s.pose[Joint::spine].isApprox(Eigen::Matrix3d::Identity(), 1e-12));  // trunk channels default to 0
  CHECK(s.pose.root_offset.x() == Approx(0.5 * 2.0 * t));
  CHECK(s.pose.root_offset.z() == 0.0);
  CHECK(s.lift == 0.1);
}

TEST_CASE("A copy of a built-in motion file is the built-in motion, bit for bit") {
  // A file's variation is drawn as for a motion named by its stem, so a copy named like the
  // built-in reproduces it whatever the seed.
  const std::string dir = test::fresh_directory("motion-copy");
  for (const std::string& name : motion_names()) {
    INFO(name);
    const std::string copy = dir + "/" + name + ".motion";
    test::write_text(copy, find_sequence_file(name, SequenceKind::motion).text);
    for (const std::uint64_t seed : {0, 5})
      for (const double t : {0.0, 0.21, 0.5, 0.93})
        CHECK(same_bits(Motion(copy, seed, 1.6).sample(t), Motion(name, seed, 1.6).sample(t)));
  }
}

TEST_CASE("Motion files: names of files and built-ins") {
  CHECK(names_a_file("dir/walk", SequenceKind::motion));
  CHECK(names_a_file("walk.motion", SequenceKind::motion));
  CHECK_FALSE(names_a_file("walk", SequenceKind::motion));
  CHECK_FALSE(names_a_file("walk.body", SequenceKind::motion));
  CHECK_THROWS_AS(Motion("no/such/file.motion", 1, 1.7), InputError);
  CHECK_THROWS_AS(Motion("nosuch.motion", 1, 1.7), InputError);
  try {
    Motion("moonwalk", 1, 1.7);
    FAIL("no exception");
  } catch (const OptionError& error) {
    CHECK_THAT(std::string(error.what()), Contains("run-circle, dance, sprint, walk, jump, or a .motion file"));
  }
  const std::string dir = test::fresh_directory("motion-dir");
  std::filesystem::create_directories(dir + "/x.motion");
  CHECK_THROWS_WITH(Motion(dir + "/x.motion", 1, 1.7), Contains("is a directory"));
}

TEST_CASE("Motion file errors name the file, the line and what is wrong") {
  CHECK_THAT(error_of(still_limbs + "trunk_lean = 2 * leen\n"), Contains("test.motion:8: unknown variable 'leen'"));
  CHECK_THAT(error_of(still_limbs + "trunk_lean = tan(t)\n"), Contains("test.motion:8: unknown function 'tan'"));
  CHECK_THAT(error_of(still_limbs + "trunk_lean = 2 *\n"), Contains("test.motion:8: expected a number"));
  CHECK_THAT(error_of(still_limbs + "trunk_lean = (2\n"), Contains("test.motion:8: missing ')'"));
  CHECK_THAT(error_of(still_limbs + "trunk_lean 2\n"), Contains("test.motion:8: expected '=' after 'trunk_lean'"));
  CHECK_THAT(error_of(still_limbs + "trunk_lean =\n"), Contains("test.motion:8: expected an expression after '='"));
  CHECK_THAT(error_of(still_limbs + "neck_twist = 3\n"), Contains("test.motion:8: unknown channel 'neck_twist'"));
  CHECK_THAT(error_of(still_limbs + "neck_twist = 3\n"), Contains("let neck_twist = ..."));
  CHECK_THAT(error_of(still_limbs + "= 3\n"), Contains("test.motion:8: expected 'CHANNEL = EXPRESSION'"));
  CHECK_THAT(error_of(still_limbs + "t = 3\n"), Contains("test.motion:8: 't' is a built-in variable"));
  CHECK_THAT(error_of("let x = 1\nlet x = 2\n" + still_limbs),
             Contains("test.motion:2: 'x' is already defined on line 1"));
  CHECK_THAT(error_of("let height = 1\n" + still_limbs), Contains("test.motion:1: 'height' is a built-in variable"));
  CHECK_THAT(error_of("let knee_flexion = 1\n" + still_limbs), Contains("test.motion:1: 'knee_flexion' is a channel"));
  CHECK_THAT(error_of("let sin = 1\n" + still_limbs),
             Contains("test.motion:1: 'sin' is a channel, function or keyword"));
  CHECK_THAT(error_of("let = 1\n" + still_limbs), Contains("test.motion:1: expected 'let NAME = EXPRESSION'"));
  CHECK_THAT(error_of("let y = x\nlet x = 1\n" + still_limbs), Contains("test.motion:1: unknown variable 'x'"));
  CHECK_THAT(error_of(still_limbs + "knee_flexion = 3\n"),
             Contains("test.motion:8: knee_flexion is set twice (first on line 3)"));
  CHECK_THAT(
      error_of("let a = sin(phase)\ncycles = 2\n" + still_limbs),
      Contains("test.motion:1: unknown variable 'phase': phase is defined by a 'cycles = N' line before this one"));
  CHECK_THAT(error_of("cycles = 2 * t\n" + still_limbs), Contains("test.motion:1: cycles must not depend on t"));
  CHECK_THAT(error_of("cycles = 2\ncycles = 3\n" + still_limbs), Contains("test.motion:2: cycles is set twice"));
  CHECK_THAT(error_of("cycles = 2\n" + still_limbs + "lift = sin(p)\n"),
             Contains("test.motion:9: lift depends on the side"));
  CHECK_THAT(error_of(still_limbs + "let k = knee_flexion\ntrunk_lean = k\n"),
             Contains("test.motion:9: trunk_lean depends on the side"));
  CHECK_THAT(error_of(still_limbs + "pelvis = about_q(3)\n"), Contains("test.motion:8: expected about_x(DEGREES)"));
  CHECK_THAT(error_of(still_limbs + "pelvis = about_x(3) about_y(2)\n"),
             Contains("test.motion:8: expected '*' between rotations"));
  CHECK_THAT(error_of(still_limbs + "pelvis = about_x(3 * (2)\n"), Contains("test.motion:8: missing ')'"));
  CHECK_THAT(error_of(still_limbs + "pelvis = about_x()\n"), Contains("test.motion:8: expected an angle"));
  CHECK_THAT(error_of(still_limbs + "pelvis = about_x(side)\n"),
             Contains("test.motion:8: the pelvis rotation depends on the side"));
  CHECK_THAT(error_of(still_limbs + "pelvis = about_x(1)\npelvis = about_y(1)\n"),
             Contains("test.motion:9: pelvis is set twice"));
  CHECK_THAT(error_of("description a\ndescription b\n" + still_limbs),
             Contains("test.motion:2: description given twice"));
  CHECK_THAT(error_of("description = a\n" + still_limbs), Contains("test.motion:1: expected 'description TEXT'"));
  // Columns point into the line.
  CHECK_THAT(error_of(still_limbs + "lift = 1 + wobble\n"), Contains("unknown variable 'wobble' (column 12)"));
}

TEST_CASE("Motion files must set every limb channel") {
  CHECK_THAT(error_of(""), Contains("test.motion: missing required channel 'hip_flexion'"));
  std::string without_elbow = still_limbs;
  without_elbow.erase(without_elbow.find("elbow_flexion"));
  CHECK_THAT(error_of(without_elbow), Contains("missing required channel 'elbow_flexion'"));
  CHECK_NOTHROW(parse(still_limbs));  // the rest is optional
  CHECK_NOTHROW(parse("# only comments and blanks\n\n   \n" + still_limbs + "\r\n"));
}

TEST_CASE("A channel that is not finite is a numerical error naming it") {
  const MotionDefinition motion = parse(still_limbs + "lift = 1 / (t - 0.5)\nroot_x = pow(t - 0.5, 0.5)\n");
  CHECK_NOTHROW(motion.evaluate(0.75, MotionVariation{}, 1.7));
  CHECK_THROWS_WITH(motion.evaluate(0.5, MotionVariation{}, 1.7), Contains("test.motion:8: lift is inf at t = 0.5"));
  CHECK_THROWS_AS(motion.evaluate(0.25, MotionVariation{}, 1.7), NumericalError);
}

TEST_CASE("Motion file reference lists: channels and variables") {
  const std::vector<std::string> channels = MotionDefinition::channel_names();
  CHECK(channels.size() == 16);
  CHECK(channels.front() == "hip_flexion");
  CHECK(channels.back() == "cycles");
  CHECK(MotionDefinition::built_in_variables().size() == 11);
}
