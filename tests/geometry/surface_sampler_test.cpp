#include <catch2/catch.hpp>

#include "seqsim/core/error.hpp"
#include "seqsim/geometry/surface_sampler.hpp"

using namespace seqsim;

TEST_CASE("surface samples fall on triangles in proportion to their areas") {
  // Three disjoint triangles with areas 1 : 3 : 0.5, separated along x.
  TriangleSoup mesh;
  mesh.V.resize(9, 3);
  mesh.V << 0, 0, 0, 1, 0, 0, 0, 2, 0,     //
      10, 0, 0, 13, 0, 0, 10, 2, 0,        //
      20, 0, 0, 20.5, 0, 0, 20, 2, 0;
  mesh.F.resize(3, 3);
  mesh.F << 0, 1, 2, 3, 4, 5, 6, 7, 8;
  const Eigen::VectorXd areas = face_areas(mesh);
  const SurfaceSampler sampler(mesh, areas);
  Rng rng(5);
  double counts[3] = {0, 0, 0};
  const int n = 450000;
  bool in_plane = true;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d p = sampler.sample(rng);
    const int triangle = p.x() < 5 ? 0 : (p.x() < 15 ? 1 : 2);
    ++counts[triangle];
    in_plane = in_plane && p.z() == 0.0 && p.y() >= 0.0;
  }
  CHECK(in_plane);
  CHECK(counts[0] / n == Approx(1.0 / 4.5).margin(3e-3));
  CHECK(counts[1] / n == Approx(3.0 / 4.5).margin(3e-3));
  CHECK(counts[2] / n == Approx(0.5 / 4.5).margin(3e-3));
}

TEST_CASE("points are uniform within a triangle") {
  TriangleSoup mesh;
  mesh.V.resize(3, 3);
  mesh.V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  mesh.F.resize(1, 3);
  mesh.F << 0, 1, 2;
  const SurfaceSampler sampler(mesh, face_areas(mesh));
  Rng rng(11);
  // The sub-triangle x + y < 1/2 holds a quarter of the area.
  int inside = 0;
  const int n = 200000;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d p = sampler.sample(rng);
    inside += (p.x() + p.y() < 0.5);
    mean += p;
  }
  CHECK(static_cast<double>(inside) / n == Approx(0.25).margin(4e-3));
  CHECK((mean / n - Eigen::Vector3d(1.0 / 3, 1.0 / 3, 0)).norm() < 3e-3);
}

TEST_CASE("a surface without area cannot be sampled") {
  TriangleSoup mesh;
  mesh.V = Vertices::Zero(3, 3);
  mesh.F.resize(1, 3);
  mesh.F << 0, 1, 2;
  CHECK_THROWS_AS(SurfaceSampler(mesh, face_areas(mesh)), NumericalError);
}
