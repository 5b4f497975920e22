#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "seqsim/sequences/humanoid.hpp"
#include "seqsim/sequences/skinning.hpp"

using namespace seqsim;

namespace {

struct SkinnedRest {
  HumanoidModel model;
  RestMesh rest;
  SkinWeights weights;
};

const SkinnedRest& skinned() {
  static const SkinnedRest instance = [] {
    SkinnedRest s{make_humanoid("default", 1.7), {}, {}};
    s.rest = mesh_rest_pose(s.model, 3000);
    s.weights = skin_weights(s.model, s.rest.mesh.V);
    return s;
  }();
  return instance;
}

}  // namespace

TEST_CASE("Skin weights are at most four per vertex, non-negative, sorted and sum to one") {
  const SkinWeights& w = skinned().weights;
  REQUIRE(w.weights.rows() == skinned().rest.mesh.V.rows());
  for (Eigen::Index v = 0; v < w.weights.rows(); ++v) {
    CHECK(w.weights.row(v).sum() == Approx(1.0));
    CHECK(w.weights(v, 0) > 0.0);
    for (int k = 0; k < max_influences; ++k) {
      CHECK(w.weights(v, k) >= 0.0);
      CHECK(w.joints(v, k) >= 0);
      CHECK(w.joints(v, k) < joint_count);
      if (k > 0) CHECK(w.weights(v, k) <= w.weights(v, k - 1));
    }
  }
}

TEST_CASE("Vertices far along a limb follow that limb's joint alone") {
  const SkinnedRest& s = skinned();
  // The fingertip vertex (largest x) is moved by the left wrist, the toe tip (largest z) by an ankle.
  Eigen::Index fingertip, toe;
  s.rest.mesh.V.col(0).maxCoeff(&fingertip);
  s.rest.mesh.V.col(2).maxCoeff(&toe);
  CHECK(s.weights.joints(fingertip, 0) == index(Joint::left_wrist));
  CHECK(s.weights.weights(fingertip, 0) > 0.99);
  CHECK((s.weights.joints(toe, 0) == index(Joint::left_ankle) || s.weights.joints(toe, 0) == index(Joint::right_ankle)));
  CHECK(s.weights.weights(toe, 0) > 0.99);
}

TEST_CASE("Vertices at the elbow blend upper arm and forearm") {
  const SkinnedRest& s = skinned();
  const Eigen::Vector3d elbow = s.model.joints[index(Joint::left_elbow)];
  Eigen::Index nearest = 0;
  (s.rest.mesh.V.rowwise() - elbow.transpose()).rowwise().squaredNorm().minCoeff(&nearest);
  double upper = 0.0, fore = 0.0;
  for (int k = 0; k < max_influences; ++k) {
    if (s.weights.joints(nearest, k) == index(Joint::left_shoulder)) upper = s.weights.weights(nearest, k);
    if (s.weights.joints(nearest, k) == index(Joint::left_elbow)) fore = s.weights.weights(nearest, k);
  }
  CHECK(upper > 0.2);
  CHECK(fore > 0.2);
  CHECK(upper + fore > 0.95);
}

TEST_CASE("Thighs do not move each other") {
  const SkinnedRest& s = skinned();
  for (Eigen::Index v = 0; v < s.rest.mesh.V.rows(); ++v) {
    // A hand's width below the crotch (0.73 m), a vertex of the left leg (x > 0) has no
    // right-leg weight worth a millimetre even when the legs are half a metre apart.
    if (s.rest.mesh.V(v, 1) > 0.62 || s.rest.mesh.V(v, 0) <= 0.0) continue;
    for (int k = 0; k < max_influences; ++k)
      if (s.weights.joints(v, k) == index(Joint::right_hip) || s.weights.joints(v, k) == index(Joint::right_knee))
        CHECK(s.weights.weights(v, k) < 1e-3);
  }
}

TEST_CASE("Skinning with identity transforms reproduces the rest mesh, with one rigid motion moves it rigidly") {
  const SkinnedRest& s = skinned();
  std::array<JointTransform, joint_count> transforms;
  CHECK(linear_blend_skinning(s.rest.mesh.V, s.weights, transforms).isApprox(s.rest.mesh.V, 1e-14));
  JointTransform motion;
  motion.rotation = Eigen::AngleAxisd(0.8, Eigen::Vector3d(0.2, 1.0, 0.1).normalized()).toRotationMatrix();
  motion.translation = {0.5, -0.2, 3.0};
  transforms.fill(motion);
  const Vertices moved = linear_blend_skinning(s.rest.mesh.V, s.weights, transforms);
  const Vertices expected = (s.rest.mesh.V * motion.rotation.transpose()).rowwise() + motion.translation.transpose();
  CHECK((moved - expected).cwiseAbs().maxCoeff() < 1e-12);
}
