#include <tbb/global_control.h>

#include <Eigen/SVD>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "seqsim/core/error.hpp"
#include "seqsim/sequences/mesh_topology.hpp"
#include "seqsim/sequences/synthetic_sequence.hpp"
#include "test_support.hpp"

using namespace seqsim;

namespace {

constexpr double pi = 3.14159265358979323846;

SyntheticSequenceParameters small(const std::string& motion, int frames = 12, std::uint64_t seed = 1) {
  SyntheticSequenceParameters p;
  p.motion = motion;
  p.frames = frames;
  p.target_vertices = 3000;
  p.seed = seed;
  return p;
}

/// Heading (rotation about +y, 0 = facing +z) of the trunk in \p posed relative to the rest
/// mesh: the best-fit rotation (Kabsch) of the trunk vertices applied to +z.
double trunk_heading(const TriangleSoup& rest, const TriangleSoup& posed, double height) {
  std::vector<Eigen::Index> trunk;
  for (Eigen::Index v = 0; v < rest.V.rows(); ++v)
    if (rest.V(v, 1) > 0.62 * height && rest.V(v, 1) < 0.78 * height && std::abs(rest.V(v, 0)) < 0.1 * height)
      trunk.push_back(v);
  Eigen::MatrixXd a(trunk.size(), 3), b(trunk.size(), 3);
  for (std::size_t i = 0; i < trunk.size(); ++i) a.row(i) = rest.V.row(trunk[i]), b.row(i) = posed.V.row(trunk[i]);
  a.rowwise() -= a.colwise().mean();
  b.rowwise() -= b.colwise().mean();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a.transpose() * b, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d R = svd.matrixV() * svd.matrixU().transpose();
  if (R.determinant() < 0) {
    Eigen::Matrix3d flip = Eigen::Matrix3d::Identity();
    flip(2, 2) = -1;
    R = svd.matrixV() * flip * svd.matrixU().transpose();
  }
  const Eigen::Vector3d facing = R * Eigen::Vector3d::UnitZ();
  return std::atan2(facing.x(), facing.z());
}

}  // namespace

TEST_CASE("Every frame of every motion is a closed manifold with the rest mesh's faces") {
  for (const std::string& motion : motion_names()) {
    INFO(motion);
    const SyntheticSequence sequence(small(motion, 8));
    const TriangleSoup& rest = sequence.rest_mesh();
    REQUIRE(check_closed_manifold(rest).is_closed_manifold());
    for (int k = 0; k < sequence.frame_count(); ++k) {
      INFO("frame " << k);
      const TriangleSoup frame = sequence.frame(k);
      CHECK(frame.V.rows() == rest.V.rows());
      CHECK(frame.F == rest.F);
      const ManifoldReport report = check_closed_manifold(frame);  // constant topology, checked anyway
      CHECK(report.is_closed_manifold());
      CHECK(report.genus() == 0);
      CHECK(frame.V.allFinite());
      // Standing on the ground or above it, never below, and never flying off.
      CHECK(frame.V.col(1).minCoeff() > -0.02);
      CHECK(frame.V.col(1).minCoeff() < 0.5);
      CHECK((frame.V - rest.V).rowwise().norm().maxCoeff() > 0.01);  // it moved
    }
  }
}

TEST_CASE("The rest mesh has the requested height and the vertex count is near the target") {
  SyntheticSequenceParameters p = small("walk", 2);
  p.height = 1.85;
  p.target_vertices = 6000;
  const SyntheticSequence sequence(p);
  const Vertices& V = sequence.rest_mesh().V;
  CHECK(V.col(1).maxCoeff() - V.col(1).minCoeff() == Approx(1.85).epsilon(0.02));
  CHECK(static_cast<double>(V.rows()) == Approx(6000).epsilon(0.25));
  CHECK(static_cast<double>(V.rows()) == Approx(6000).epsilon(0.05));  // what mesh_rest_pose aims for
  // A standing walker is nearly as tall as the rest pose.
  const Vertices first = sequence.frame(0).V;
  CHECK(first.col(1).maxCoeff() - first.col(1).minCoeff() == Approx(1.85).epsilon(0.06));
}

TEST_CASE("The same parameters give identical frames, whatever the thread count") {
  const SyntheticSequence a(small("dance", 10, 5));
  TriangleSoup serial_frame;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    const SyntheticSequence b(small("dance", 10, 5));
    serial_frame = b.frame(7);
  }
  const TriangleSoup parallel_frame = a.frame(7);
  CHECK(parallel_frame.V == serial_frame.V);
  CHECK(parallel_frame.F == serial_frame.F);
}

TEST_CASE("Different seeds and different motions give different frames") {
  const SyntheticSequence seed_1(small("sprint", 10, 1)), seed_2(small("sprint", 10, 2)),
      walk(small("walk", 10, 1));
  CHECK(seed_1.rest_mesh().V == seed_2.rest_mesh().V);  // the body does not depend on the seed
  const double seed_change = (seed_1.frame(3).V - seed_2.frame(3).V).rowwise().norm().mean();
  const double motion_change = (seed_1.frame(3).V - walk.frame(3).V).rowwise().norm().mean();
  CHECK(seed_change > 0.01);
  CHECK(motion_change > 0.05);
}

TEST_CASE("Run-circle turns the body through one full turn while the root goes around a circle") {
  const int frames = 24;
  const SyntheticSequence sequence(small("run-circle", frames, 1));
  const double height = sequence.parameters().height;
  double unwrapped = 0.0, previous = trunk_heading(sequence.rest_mesh(), sequence.frame(0), height);
  CHECK(std::abs(previous) < 0.25);  // facing +z at the start (the trunk twists a little)
  std::vector<Eigen::Vector3d> centres;
  for (int k = 0; k < frames; ++k) {
    const TriangleSoup frame = sequence.frame(k);
    const double heading = trunk_heading(sequence.rest_mesh(), frame, height);
    double step = heading - previous;
    step -= 2.0 * pi * std::round(step / (2.0 * pi));
    CHECK(step > -0.05);  // it only ever turns one way (left)
    unwrapped += step;
    previous = heading;
    if (k == frames / 2) CHECK(std::cos(heading) < -0.9);  // half way: facing -z
    centres.push_back(frame.V.colwise().mean());
  }
  CHECK(unwrapped == Approx(2.0 * pi * (frames - 1) / frames).margin(0.2));
  // The centroid circles around the centre of the path: constant distance from it.
  Eigen::Vector3d middle = Eigen::Vector3d::Zero();
  for (const auto& c : centres) middle += c / frames;
  for (const auto& c : centres) {
    const double radius = Eigen::Vector2d(c.x() - middle.x(), c.z() - middle.z()).norm();
    CHECK(radius == Approx(1.5 * height).epsilon(0.15));
  }
}

TEST_CASE("Synthetic sequence parameters are checked before any work") {
  SyntheticSequenceParameters p = small("walk");
  p.frames = 0;
  CHECK_THROWS_AS(SyntheticSequence(p), OptionError);
  p = small("waltz");
  CHECK_THROWS_AS(SyntheticSequence(p), OptionError);
  p = small("walk");
  p.body = "tiny";
  CHECK_THROWS_AS(SyntheticSequence(p), OptionError);
  p = small("walk");
  p.target_vertices = 5;
  CHECK_THROWS_AS(SyntheticSequence(p), OptionError);
  p = small("walk");
  p.height = 0.0;
  CHECK_THROWS_AS(SyntheticSequence(p), OptionError);
  const SyntheticSequence sequence(small("walk", 3));
  CHECK_THROWS_AS(sequence.frame(3), std::out_of_range);
  CHECK_THROWS_AS(sequence.frame(-1), std::out_of_range);
}

TEST_CASE("Writing a sequence names frames in order and removes stale frames of a longer one") {
  const std::string dir = test::fresh_directory("sequence-write");
  test::write_text(dir + "/frame_0009.obj", "stale");
  test::write_text(dir + "/notes.txt", "kept");
  const SyntheticSequence sequence(small("jump", 3));
  const std::vector<std::string> paths = write_sequence(sequence, dir + "/");
  REQUIRE(paths.size() == 3);
  CHECK(std::filesystem::path(paths[2]).filename() == "frame_0002.obj");
  CHECK(frame_file_name(12345) == "frame_12345.obj");
  for (const auto& path : paths) CHECK(std::filesystem::exists(path));
  CHECK_FALSE(std::filesystem::exists(dir + "/frame_0009.obj"));
  CHECK(std::filesystem::exists(dir + "/notes.txt"));
  test::write_text(dir + "/blocker", "a file");
  CHECK_THROWS_AS(write_sequence(sequence, dir + "/blocker/sub"), OutputError);
}
