// The template family's projection mapping where a ray meets the model more than once: the
// paper's rule takes the largest feature value (Rustamov, section 2), not the farthest hit.

#include <catch2/catch.hpp>

#include "seqsim/descriptors/template_mapping.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "test_support.hpp"
#include "volume_test_shapes.hpp"

using namespace seqsim;

namespace {

Eigen::VectorXd projected(const TriangleSoup& model, TemplateFeature feature, const Vertices& points,
                          ProjectionHit rule = ProjectionHit::largest) {
  MappingOptions options;
  options.mapping = TemplateMapping::Projection;
  options.projection_hit = rule;
  return map_feature(model, feature_function(model, feature), points, options);
}

}  // namespace

TEST_CASE("template projection takes the hit with the largest feature value, not the farthest one") {
  // A torus about z (R = 2, r = 0.5): a ray along -x meets it at x = -1.5, where the outward
  // normal points at the axis (+x), and at x = -2.5, the farthest hit, where it points along -x.
  const TriangleSoup t = torus(2.0, 0.5, 192, 96);
  Vertices points(3, 3);
  points << -1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0;
  const Eigen::VectorXd normal_x = projected(t, TemplateFeature::NormalX, points);
  CHECK(normal_x[0] > 0.99);  // the nearer hit's +1; the farthest hit would give -1
  CHECK(normal_x[1] > 0.99);  // along +x the farthest hit (+1) is the larger
  CHECK(normal_x[2] == 0.0);  // the axis misses the torus
  // The distance to the centre is largest at the farthest hit: the extent, as before.
  const Eigen::VectorXd distance = projected(t, TemplateFeature::DistanceToCentre, points);
  CHECK(distance[0] == Approx(2.5).epsilon(1e-5));
  CHECK(distance[1] == Approx(2.5).epsilon(1e-5));

  // Three concentric spheres: every ray meets each once, and the mean curvature 1 / radius is
  // largest on the innermost, the last of three hits.
  const TriangleSoup spheres = test::merged({icosphere(3, 3.0), icosphere(3, 2.0), icosphere(3, 1.0)});
  const Vertices directions = icosphere(1).V * test::some_rotation().transpose();  // not through vertices
  const Eigen::VectorXd mean = projected(spheres, TemplateFeature::MeanCurvature, directions);
  CHECK(mean.minCoeff() == Approx(1.0).epsilon(0.02));
  CHECK(mean.maxCoeff() == Approx(1.0).epsilon(0.02));
  const Eigen::VectorXd extent = projected(spheres, TemplateFeature::DistanceToCentre, directions);
  CHECK(extent.minCoeff() == Approx(3.0).epsilon(0.02));
}

TEST_CASE("template projection with projection_hit=farthest takes the farthest hit for every feature") {
  const TriangleSoup t = torus(2.0, 0.5, 192, 96);
  Vertices points(2, 3);
  points << -1.0, 0.0, 0.0, 1.0, 0.0, 0.0;
  const Eigen::VectorXd normal_x = projected(t, TemplateFeature::NormalX, points, ProjectionHit::farthest);
  CHECK(normal_x[0] < -0.99);  // x = -2.5, normal along -x
  CHECK(normal_x[1] > 0.99);
  const TriangleSoup spheres = test::merged({icosphere(3, 3.0), icosphere(3, 2.0), icosphere(3, 1.0)});
  const Vertices directions = icosphere(1).V * test::some_rotation().transpose();
  const Eigen::VectorXd mean = projected(spheres, TemplateFeature::MeanCurvature, directions, ProjectionHit::farthest);
  CHECK(mean.maxCoeff() == Approx(1.0 / 3.0).epsilon(0.02));  // the outermost sphere's 1 / 3
  // The distance feature is the same under both rules, bit for bit.
  CHECK(projected(spheres, TemplateFeature::DistanceToCentre, directions, ProjectionHit::farthest) ==
        projected(spheres, TemplateFeature::DistanceToCentre, directions, ProjectionHit::largest));
}
