#include <tbb/global_control.h>

#include <catch2/catch.hpp>
#include <cmath>

#include "seqsim/core/error.hpp"
#include "seqsim/geometry/signed_volume.hpp"
#include "seqsim/geometry/triangle_soup.hpp"
#include "seqsim/sequences/level_set_mesher.hpp"
#include "seqsim/sequences/mesh_topology.hpp"

using namespace seqsim;

namespace {

constexpr double pi = 3.14159265358979323846;

TriangleSoup sphere_mesh(double radius, double voxel, const Eigen::Vector3d& shift = Eigen::Vector3d::Zero()) {
  LevelSetMeshingParameters parameters;
  parameters.voxel_size = voxel;
  parameters.grid_shift = shift;
  const Eigen::AlignedBox3d bounds(Eigen::Vector3d::Constant(-radius), Eigen::Vector3d::Constant(radius));
  return mesh_level_set([radius](const Eigen::Vector3d& p) { return p.norm() - radius; }, bounds, parameters);
}

}  // namespace

TEST_CASE("Level set of a sphere meshes to a closed outward sphere with the right area and volume") {
  const TriangleSoup mesh = sphere_mesh(1.0, 0.05);
  const ManifoldReport report = check_closed_manifold(mesh);
  CHECK(report.is_closed_manifold());
  CHECK(report.genus() == 0);
  CHECK(face_areas(mesh).sum() == Approx(4.0 * pi).epsilon(0.01));
  CHECK(signed_volume(mesh) == Approx(4.0 / 3.0 * pi).epsilon(0.01));  // positive: outward
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) CHECK(std::abs(mesh.V.row(v).norm() - 1.0) < 0.01);
}

TEST_CASE("Level set of a torus has genus 1") {
  LevelSetMeshingParameters parameters;
  parameters.voxel_size = 0.04;
  const auto torus = [](const Eigen::Vector3d& p) {
    return Eigen::Vector2d(Eigen::Vector2d(p.x(), p.z()).norm() - 1.0, p.y()).norm() - 0.3;
  };
  const TriangleSoup mesh =
      mesh_level_set(torus, Eigen::AlignedBox3d(Eigen::Vector3d(-1.3, -0.3, -1.3), Eigen::Vector3d(1.3, 0.3, 1.3)),
                     parameters);
  const ManifoldReport report = check_closed_manifold(mesh);
  CHECK(report.is_closed_manifold());
  CHECK(report.genus() == 1);
}

TEST_CASE("Halving the voxel size about quadruples the vertex count") {
  const double coarse = static_cast<double>(sphere_mesh(1.0, 0.08).V.rows());
  const double fine = static_cast<double>(sphere_mesh(1.0, 0.04).V.rows());
  CHECK(fine / coarse == Approx(4.0).epsilon(0.1));
}

TEST_CASE("A shifted grid gives a different valid mesh of the same surface") {
  const TriangleSoup a = sphere_mesh(1.0, 0.05), b = sphere_mesh(1.0, 0.05, Eigen::Vector3d(0.5, 0.25, 0.75));
  CHECK_FALSE((a.V.rows() == b.V.rows() && a.V == b.V));
  CHECK(check_closed_manifold(b).is_closed_manifold());
  CHECK(face_areas(b).sum() == Approx(face_areas(a).sum()).epsilon(0.005));
}

TEST_CASE("Level set meshing does not depend on the thread count") {
  TriangleSoup one, many;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = sphere_mesh(1.0, 0.03);
  }
  many = sphere_mesh(1.0, 0.03);
  CHECK(one.V == many.V);
  CHECK(one.F == many.F);
}

TEST_CASE("Level set meshing rejects bad parameters") {
  LevelSetMeshingParameters parameters;
  const auto sdf = [](const Eigen::Vector3d& p) { return p.norm() - 1.0; };
  const Eigen::AlignedBox3d box(Eigen::Vector3d::Constant(-1), Eigen::Vector3d::Constant(1));
  parameters.voxel_size = 0.0;
  CHECK_THROWS_AS(mesh_level_set(sdf, box, parameters), OptionError);
  parameters.voxel_size = 0.1;
  parameters.adaptivity = 1.5;
  CHECK_THROWS_AS(mesh_level_set(sdf, box, parameters), OptionError);
  parameters.adaptivity = 0.0;
  CHECK_THROWS_AS(mesh_level_set(sdf, Eigen::AlignedBox3d(), parameters), OptionError);
}
