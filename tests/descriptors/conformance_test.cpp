// Checks every registered descriptor passes, by being registered: a finite vector of one
// dimension for every frame, invariance to vertex and face relabelling and to the rigid motions
// and scaling the descriptor declares (Descriptor::invariance()), results that do not depend on
// the thread count, and parameters that round-trip through their text form.

#include <tbb/global_control.h>

#include <catch2/catch.hpp>
#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "descriptor_checks.hpp"
#include "seqsim/descriptors/registry.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "test_support.hpp"

using namespace seqsim;

namespace {

/// An ellipsoid with bumps: no symmetry, so PCA axes and spectra are well defined.
TriangleSoup lumpy() {
  TriangleSoup mesh = icosphere(3, 1.0);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    const Eigen::Vector3d p = mesh.V.row(v).transpose();
    const double bump = 1.0 + 0.12 * std::sin(3.0 * p.x() + 1.0) * std::cos(2.0 * p.y()) + 0.08 * p.z() * p.z();
    mesh.V.row(v) = (bump * Eigen::Vector3d(1.3 * p.x(), 0.9 * p.y(), 0.6 * p.z())).transpose();
  }
  return mesh;
}

/// \p mesh as a frame of \p run (the same frame index and seed for every mesh: relabelled copies
/// then draw the same random numbers), described on \p threads threads.
Eigen::VectorXd describe(const Descriptor& descriptor, const TriangleSoup& mesh,
                         const std::shared_ptr<const RunContext>& run, int threads = 2) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  return descriptor.compute(FrameContext(mesh, 0, 7, run));
}

/// The similarity transform made of every part \p claimed says leaves the distances unchanged
/// (the run's up axis is y); one transform, so that the check costs one description.
struct Motion {
  std::string what;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double scale = 1.0;
};

Motion claimed_motion(const Invariance& claimed) {
  Motion motion;
  if (claimed.rotation == Invariance::Rotation::any) {
    motion.R = Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    motion.what += "rotation ";
  } else if (claimed.rotation == Invariance::Rotation::about_up_axis) {
    motion.R = Eigen::AngleAxisd(2.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
    motion.what += "rotation about the up axis ";
  }
  if (claimed.translation) {
    motion.t = Eigen::Vector3d(0.4, -1.3, 2.1);
    motion.what += "translation ";
  }
  if (claimed.scale) {
    motion.scale = 2.7;
    motion.what += "scaling";
  }
  return motion;
}

}  // namespace

TEST_CASE("every registered descriptor is finite, relabelling-invariant, thread-count independent and round-trips its parameters") {
  const TriangleSoup shape = lumpy();
  const TriangleSoup other = torus(1.0, 0.35, 48, 24);
  const TriangleSoup relabelled = test::relabelled(shape);
  for (const DescriptorFamily* family : descriptor_families()) {
    for (const std::string& name : family->descriptor_names()) {
      DYNAMIC_SECTION(family->name() << ": " << name) {
        const auto descriptor = make_descriptor(name);
        CHECK(descriptor->name() == name);
        CHECK(&family_of(name) == family);

        // Frames of one run whose first frame is the shape (a fresh run per descriptor: nothing
        // is shared between descriptors through it), as the pipeline gives them.
        const auto run = RunContext::from_first_frame(shape);
        const Eigen::VectorXd one = describe(*descriptor, shape, run, 1);
        REQUIRE(one.size() > 0);
        CHECK(one.allFinite());
        // Bit for bit on any thread count: seeds derive from the frame seed, not from the schedule.
        const Eigen::VectorXd two = describe(*descriptor, shape, run, 2);
        CHECK(one == two);

        const Eigen::VectorXd apart = describe(*descriptor, other, run);
        REQUIRE(apart.size() == one.size());
        CHECK(apart.allFinite());
        // Relabelled vertices and faces describe the same surface: closer to it by far than a
        // different shape is (sampled descriptors draw other samples, so not bit for bit).
        const Eigen::VectorXd same = describe(*descriptor, relabelled, run);
        REQUIRE(same.size() == one.size());
        const double different = descriptor->distance(one, apart);
        CHECK(different > 0.0);
        CHECK(descriptor->distance(one, same) <= 0.25 * different);

        // The whole run moved as the descriptor claims not to notice (its first frame too: the
        // run's units and grids move with it): as close as relabelling must be. Voxel grids stay
        // axis-aligned and samples fall elsewhere, so not bit for bit.
        if (const Motion motion = claimed_motion(descriptor->invariance()); !motion.what.empty()) {
          INFO("claimed invariance: " << motion.what);
          const TriangleSoup moved = transformed(shape, motion.R, motion.t, motion.scale);
          const Eigen::VectorXd after_motion = describe(*descriptor, moved, RunContext::from_first_frame(moved));
          REQUIRE(after_motion.size() == one.size());
          CHECK(descriptor->distance(one, after_motion) <= 0.25 * different);
        }

        // Every parameter reads back its own text unchanged.
        const auto before = descriptor->parameters();
        for (const ParameterValue& p : before) {
          INFO(name << "." << p.name << " = " << p.value);
          CHECK(p.value == p.default_value);
          CHECK_NOTHROW(descriptor->set_parameter(p.name, p.value));
        }
        const auto after = descriptor->parameters();
        REQUIRE(after.size() == before.size());
        for (std::size_t k = 0; k < after.size(); ++k) CHECK(after[k].value == before[k].value);
      }
    }
  }
}
