#include <catch2/catch.hpp>
#include <string>

#include "seqsim/core/error.hpp"
#include "seqsim/sequences/humanoid.hpp"
#include "seqsim/sequences/mesh_topology.hpp"

using namespace seqsim;

TEST_CASE("Rest meshes of every body are one closed genus-0 manifold of the requested height") {
  for (const std::string& body : body_names()) {
    INFO(body);
    const HumanoidModel model = make_humanoid(body, 1.7);
    const RestMesh rest = mesh_rest_pose(model, 3000);
    const ManifoldReport report = check_closed_manifold(rest.mesh);
    CHECK(report.is_closed_manifold());
    CHECK(report.genus() == 0);
    CHECK(report.unreferenced_vertices == 0);
    const Eigen::Vector3d low = rest.mesh.V.colwise().minCoeff(), high = rest.mesh.V.colwise().maxCoeff();
    CHECK(high.y() - low.y() == Approx(1.7).epsilon(0.02));
    CHECK(std::abs(low.y()) < 0.01);  // soles on the ground
    // Symmetric about x = 0, arms spread wider than the body is deep, toes towards +z.
    CHECK(low.x() == Approx(-high.x()).margin(rest.voxel_size));
    CHECK(high.x() - low.x() > 2.0 * (high.z() - low.z()));
    CHECK(high.z() > -low.z());
  }
}

TEST_CASE("Rest mesh vertex count lands near the target") {
  const HumanoidModel model = make_humanoid("default", 1.7);
  for (const int target : {1000, 5000, 20000}) {
    INFO(target);
    const RestMesh rest = mesh_rest_pose(model, target);
    CHECK(static_cast<double>(rest.mesh.V.rows()) == Approx(target).epsilon(0.05));
    CHECK(rest.meshing_passes >= 1);
    CHECK(check_closed_manifold(rest.mesh).is_closed_manifold());
  }
}

TEST_CASE("Height scales the whole body") {
  const HumanoidModel tall = make_humanoid("default", 1.9), short_one = make_humanoid("default", 1.2);
  CHECK(tall.bounds().sizes().y() / short_one.bounds().sizes().y() == Approx(1.9 / 1.2).epsilon(0.01));
  const RestMesh rest = mesh_rest_pose(short_one, 2000);
  CHECK(rest.mesh.V.col(1).maxCoeff() - rest.mesh.V.col(1).minCoeff() == Approx(1.2).epsilon(0.02));
}

TEST_CASE("Body shapes differ in proportions") {
  const HumanoidModel standard = make_humanoid("default", 1.7), stocky = make_humanoid("stocky", 1.7),
                      slender = make_humanoid("slender", 1.7);
  const auto hip_height = [](const HumanoidModel& m) { return m.joints[index(Joint::left_hip)].y(); };
  const auto thigh_radius = [](const HumanoidModel& m) {
    for (const BodyPart& part : m.parts)
      if (part.joint == Joint::left_hip) return part.shape.radius_a;
    return 0.0;
  };
  CHECK(hip_height(stocky) < 0.95 * hip_height(standard));
  CHECK(hip_height(slender) > 1.02 * hip_height(standard));
  CHECK(thigh_radius(stocky) > 1.2 * thigh_radius(standard));
  CHECK(thigh_radius(slender) < 0.9 * thigh_radius(standard));
}

TEST_CASE("Humanoid signed distance is negative inside the trunk and positive beside it") {
  const HumanoidModel model = make_humanoid("default", 1.7);
  CHECK(model.signed_distance(model.joints[index(Joint::pelvis)]) < -0.03);
  CHECK(model.signed_distance({0.0, 1.0, 1.0}) > 0.5);
  CHECK(model.joint_distance(Joint::left_elbow, model.joints[index(Joint::left_elbow)]) < 0.0);
  CHECK(model.joint_distance(Joint::left_elbow, model.joints[index(Joint::right_elbow)]) > 0.5);
}

TEST_CASE("Unknown bodies and bad targets are option errors that say what is valid") {
  try {
    make_humanoid("giant", 1.7);
    FAIL("no exception");
  } catch (const OptionError& error) {
    const std::string message = error.what();
    CHECK(message.find("giant") != std::string::npos);
    CHECK(message.find("default, stocky, slender") != std::string::npos);
  }
  CHECK_THROWS_AS(make_humanoid("default", 0.0), OptionError);
  CHECK_THROWS_AS(make_humanoid("default", -1.7), OptionError);
  const HumanoidModel model = make_humanoid("default", 1.7);
  CHECK_THROWS_AS(mesh_rest_pose(model, 10), OptionError);
  CHECK_THROWS_AS(mesh_rest_pose(model, max_target_vertices + 1), OptionError);
}
