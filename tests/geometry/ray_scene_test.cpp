// The Embree ray scene and its pool: a scene refitted to new vertex positions casts like a new one.

#include <catch2/catch.hpp>

#include "body_test_shapes.hpp"
#include "seqsim/geometry/ray_scene.hpp"
#include "seqsim/geometry/shape_diameter.hpp"

using namespace seqsim;

TEST_CASE("a pooled scene refitted to another pose casts like a scene built for it") {
  const TriangleSoup mesh = test::limb_body(0.12, 30.0, 60, 16);
  const TriangleSoup pose = test::limb_body(0.12, 80.0, 60, 16);
  RayScenePool pool(true, 2);
  { const auto scene = pool.acquire(mesh); }
  const auto refitted = pool.acquire(pose);
  CHECK(pool.builds() == 1);
  CHECK(pool.refits() == 1);
  const RayScene fresh(pose, false);
  const ShapeDiameterValues a = shape_diameter(pose, *refitted, {}, 11), b = shape_diameter(pose, fresh, {}, 11);
  CHECK((a.raw - b.raw).cwiseAbs().maxCoeff() < 1e-6);
  CHECK(a.counts.missed == b.counts.missed);
}
