// Template family with the pose-oblivious per-vertex values as feature functions: shape diameter
// (feature=shape-diameter) and centricity (feature=centricity). The template's own descriptor, rigid-motion and scale
// invariance, and the frame's values taken from the per-frame shared DF/CF.
#include <catch2/catch.hpp>
#include <cmath>

#include "descriptor_checks.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/pose_oblivious_values.hpp"
#include "seqsim/descriptors/registry.hpp"
#include "seqsim/descriptors/template_descriptors.hpp"
#include "seqsim/geometry/frame_normalization.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "template_test_shapes.hpp"
#include "test_support.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;

namespace {

Eigen::VectorXd unit_vector(Eigen::Index size) {
  Eigen::VectorXd e = Eigen::VectorXd::Zero(size);
  e[0] = 1.0;
  return e;
}

std::unique_ptr<Descriptor> with_feature(const char* name, const char* feature) {
  auto d = make_descriptor(name);
  d->set_parameter("feature", feature);
  return d;
}

// The template's own DF and CF use the rays and sources of a frame of seed 0.
constexpr std::uint64_t template_seed = 0;

// Smooth one-component shapes. The tripod of the other template tests (four intersecting boxes)
// is left out: its DF and CF move by up to 1.3% and 4.6% under a rigid motion (measured), more
// than the values' own invariance on smooth shapes.
std::vector<test::NamedShape> smooth_shapes() {
  return {{"blob", test::template_blob()}, {"bent torus", test::template_bent_torus()}};
}

bool is_diameter(const char* feature) { return std::string(feature) == "shape-diameter"; }

}  // namespace

TEST_CASE("template shape diameter and centricity features: the template's own descriptor is (1, 0, ..., 0)") {
  const TriangleSoup sphere = icosphere(3);
  for (const char* feature : {"shape-diameter", "centricity"}) {
    INFO("feature " << feature);
    // The icosphere as a frame, on the sphere template (its normalised self): mapped f = f_T at
    // every template vertex up to DF's float rays and cone orientation in the normalised
    // coordinates (measured 4.6e-5) and CF's fast mode (128 cells of 642 vertices), whose
    // farthest-point cells the symmetric icosphere's ties let rounding pick differently
    // (measured 6.7e-4).
    for (const char* name : {"template-sphere-mvc", "template-sphere-nearest", "template-sphere-projection"}) {
      INFO(name);
      const Eigen::VectorXd c = test::describe_frame(*with_feature(name, feature), sphere, template_seed);
      REQUIRE(c.size() == 20);
      CHECK((c - unit_vector(20)).cwiseAbs().maxCoeff() < (is_diameter(feature) ? 1e-4 : 5e-3));
    }
    // With another frame seed DF's cones turn and CF's sources move: close, not exact.
    const Eigen::VectorXd other_seed = test::describe_frame(*with_feature("template-sphere-mvc", feature), sphere, 7);
    CHECK((other_seed - unit_vector(20)).cwiseAbs().maxCoeff() < 5e-3);  // measured 2.5e-5, 9.7e-4
    // The run's first frame as the template, kept whole (template_vertices=0): the same; DF's
    // cones follow a tangent frame of the normal, which the normalising rotation does not carry
    // along (measured 6.1e-4 on the blob, 3.0e-4 on the torus); CF the same (0; its cells'
    // sources are chosen with a tolerance for ties, so the rounding of the normalised copy does
    // not pick others).
    for (const auto& [shape, mesh] : smooth_shapes()) {
      INFO(shape);
      auto own = with_feature("template-frame-mvc", feature);
      own->set_parameter("template_vertices", "0");
      const Eigen::VectorXd c = test::describe_frame(*own, mesh, template_seed);
      CHECK((c - unit_vector(20)).cwiseAbs().maxCoeff() < (is_diameter(feature) ? 2e-3 : 1e-10));
      // ... and another shape mapped to the sphere is far from it.
      const Eigen::VectorXd other =
          test::describe_frame(*with_feature("template-sphere-mvc", feature), mesh, template_seed);
      CHECK((other - unit_vector(20)).norm() > 0.05);
    }
  }
}

TEST_CASE("template shape diameter and centricity features are invariant to rigid motion and scale") {
  for (const char* feature : {"shape-diameter", "centricity"}) {
    for (const char* name : {"template-sphere-projection", "template-sphere-nearest"}) {
      const auto d = with_feature(name, feature);
      std::vector<Eigen::VectorXd> of_shapes;
      for (const auto& [shape, mesh] : smooth_shapes()) {
        INFO(name << " feature " << feature << " " << shape);
        const Eigen::VectorXd a = test::describe_frame(*d, mesh);
        for (const double angle : {0.5, 2.5}) {
          const TriangleSoup moved = transformed(mesh, test::some_rotation(angle), Eigen::Vector3d(2.0, -1.0, 0.5), 3.0);
          const Eigen::VectorXd b = test::describe_frame(*d, moved);
          INFO("angle " << angle << ": " << (a - b).norm() / a.norm());
          // Measured: DF up to 4.4e-3 (the cones' tangent frames), CF up to 3.9e-4.
          CHECK((a - b).norm() < (is_diameter(feature) ? 1e-2 : 2e-3) * a.norm());
        }
        of_shapes.push_back(a);
      }
      // ... while different shapes differ (measured at least 0.05, several times the tolerance).
      CHECK((of_shapes[0] - of_shapes[1]).norm() > 0.03);
    }
  }
}

TEST_CASE("template shape diameter and centricity features use the frame's shared DF and CF") {
  // With the whole first frame as the template, mean-value interpolation at its own vertices and
  // divide=0, g is the frame's vertex values: exactly the per-frame shared DF / CF.
  const TriangleSoup mesh = test::template_blob();
  const FrameContext frame(mesh, 0, 11, RunContext::from_first_frame(mesh));
  for (const char* feature : {"shape-diameter", "centricity"}) {
    INFO("feature " << feature);
    auto d = with_feature("template-frame-mvc", feature);
    d->set_parameter("template_vertices", "0");
    d->set_parameter("divide", "0");
    const auto& t = dynamic_cast<const TemplateDescriptor&>(*d);
    const std::vector<Eigen::VectorXd> g = t.mapped_functions(frame);
    REQUIRE(g.size() == 1);
    // The template paper's DF is over its largest value (the df descriptor's over a quantile of
    // the same shared rays).
    const Eigen::VectorXd shared = std::string(feature) == "shape-diameter"
                                       ? by_largest(frame_shape_diameter(frame, ShapeDiameterOptions{}))
                                       : frame_centricity(frame, CentricityOptions{}).normalized;
    REQUIRE(g[0].size() == shared.size());
    CHECK((g[0] - shared).cwiseAbs().maxCoeff() < 1e-9);
    // Normalised values in (0, 1]: the template's own f has no zero, so divide=1 is defined.
    CHECK(shared.minCoeff() > 0.0);
    CHECK(shared.maxCoeff() == Approx(1.0));
  }
  // The df descriptor of the same frame reads the same shared values (one computation).
  const ShapeDiameterValues* before = &frame_shape_diameter(frame, ShapeDiameterOptions{});
  make_descriptor("df")->compute(frame);
  CHECK(&frame_shape_diameter(frame, ShapeDiameterOptions{}) == before);
  // Out of range.
  CHECK_THROWS_WITH(make_descriptor("template-sphere-mvc")->set_parameter("feature", "diameter"),
                    Contains("one of distance|mean-curvature|gaussian-curvature|normal-x|normal-y|normal-z|shape-diameter|centricity"));
}
