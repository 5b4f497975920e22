// Template family, geometry pieces: frame normalisation, mean-value and Shepard interpolation,
// template decimation.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <set>
#include <tuple>

#include "seqsim/core/random.hpp"
#include "seqsim/geometry/decimation.hpp"
#include "seqsim/geometry/frame_normalization.hpp"
#include "seqsim/geometry/mean_value_coordinates.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "seqsim/geometry/shepard_interpolation.hpp"
#include "template_test_shapes.hpp"
#include "test_support.hpp"

using namespace seqsim;

TEST_CASE("template normalisation: centred, unit variance, principal axes decreasing, proper rotation") {
  for (const auto& [name, mesh] : test::asymmetric_template_shapes()) {
    INFO(name);
    const FrameNormalization n = frame_normalization(mesh);
    CHECK(n.rotation.determinant() == Approx(1.0).margin(1e-12));
    CHECK((n.rotation * n.rotation.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    const SurfaceMoments m = surface_moments(normalized(mesh, n));
    CHECK(m.centre.norm() < 1e-12);
    CHECK(m.covariance.trace() == Approx(1.0).epsilon(1e-12));
    CHECK(std::abs(m.covariance(0, 1)) < 1e-12);
    CHECK(std::abs(m.covariance(0, 2)) < 1e-12);
    CHECK(std::abs(m.covariance(1, 2)) < 1e-12);
    CHECK(m.covariance(0, 0) > m.covariance(1, 1));
    CHECK(m.covariance(1, 1) > m.covariance(2, 2));
  }
}

TEST_CASE("template normalisation undoes rotation, translation and scale, with the skewness sign rule") {
  for (const auto& [name, mesh] : test::asymmetric_template_shapes()) {
    INFO(name);
    const TriangleSoup a = normalized(mesh, frame_normalization(mesh));
    for (const double angle : {0.4, 2.1, 3.0}) {
      const TriangleSoup moved = transformed(mesh, test::some_rotation(angle), Eigen::Vector3d(0.3, -2.0, 5.0), 1.7);
      const TriangleSoup b = normalized(moved, frame_normalization(moved));
      INFO("angle " << angle);
      CHECK((a.V - b.V).cwiseAbs().maxCoeff() < 1e-9);
    }
  }
}

TEST_CASE("template normalisation steps can be switched off") {
  const TriangleSoup mesh = test::asymmetric_template_shapes()[0].mesh;
  const TriangleSoup moved = transformed(mesh, test::some_rotation(1.0), Eigen::Vector3d(1.0, 2.0, 3.0), 2.0);
  NormalizationOptions off;
  off.centre = 0;
  off.scale = 0;
  off.rotate = 0;
  const FrameNormalization none = frame_normalization(moved, off);
  CHECK((normalized(moved, none).V - moved.V).cwiseAbs().maxCoeff() == 0.0);
  NormalizationOptions no_rotation;
  no_rotation.rotate = 0;
  const FrameNormalization n = frame_normalization(moved, no_rotation);
  CHECK(n.rotation == Eigen::Matrix3d::Identity());
  CHECK(surface_moments(normalized(moved, n)).covariance.trace() == Approx(1.0));
  CHECK(std::abs(surface_moments(normalized(moved, n)).covariance(0, 1)) > 1e-3);  // not rotated to the axes
}

TEST_CASE("template mean-value interpolation reproduces linear functions inside and outside closed meshes") {
  // Ju, Schaefer, Warren 2005: linear precision, everywhere off the surface, of the exact
  // evaluation (the far field's is tested in mean_value_coordinates_test.cpp).
  MeanValueOptions exact;
  exact.far_field = 0.0;
  const std::vector<std::pair<std::string, TriangleSoup>> shapes = {
      {"icosphere", icosphere(2)},
      {"box", box(Eigen::Vector3d(2.0, 1.0, 0.6), 3)},
      {"torus", torus(1.0, 0.4, 24, 12)},
  };
  for (const auto& [name, mesh] : shapes) {
    INFO(name);
    Eigen::MatrixXd values(mesh.V.rows(), 3);
    for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) {
      const Eigen::RowVector3d p = mesh.V.row(i);
      values(i, 0) = 1.0 + p.x() + 2.0 * p.y() - 3.0 * p.z();
      values(i, 1) = p.y();
      values(i, 2) = 0.25;  // partition of unity
    }
    // Interior points: near the centre for the sphere and box, inside the tube for the torus.
    Vertices points(6, 3);
    if (name == "torus")
      points << 1.0, 0.0, 0.0, -0.9, 0.1, 0.05, 0.0, 1.1, -0.2, 0.7, 0.7, 0.1,  // inside the tube
          0.0, 0.0, 0.0, 0.0, 0.0, 2.0;                                          // hole and outside
    else
      points << 0.0, 0.0, 0.0, 0.2, -0.1, 0.1, -0.3, 0.2, 0.05, 0.1, 0.1, -0.2,  // inside
          3.0, 1.0, -2.0, 0.0, 5.0, 0.0;                                          // outside
    const Eigen::MatrixXd out = mean_value_interpolate(mesh, values, points, exact);
    for (Eigen::Index q = 0; q < points.rows(); ++q) {
      const Eigen::RowVector3d p = points.row(q);
      INFO("point " << p);
      CHECK(out(q, 0) == Approx(1.0 + p.x() + 2.0 * p.y() - 3.0 * p.z()).margin(1e-9));
      CHECK(out(q, 1) == Approx(p.y()).margin(1e-9));
      CHECK(out(q, 2) == Approx(0.25).margin(1e-12));
    }
  }
}

TEST_CASE("template mean-value interpolation: vertex values at vertices, barycentric values on faces, not linear for a curved function") {
  const TriangleSoup mesh = icosphere(2);
  Eigen::MatrixXd values(mesh.V.rows(), 1);
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) values(i, 0) = std::sin(3.0 * mesh.V(i, 0)) + mesh.V(i, 1) * mesh.V(i, 1);
  Vertices points(3, 3);
  points.row(0) = mesh.V.row(7);
  const Eigen::RowVector3d a = mesh.V.row(mesh.F(5, 0)), b = mesh.V.row(mesh.F(5, 1)), c = mesh.V.row(mesh.F(5, 2));
  points.row(1) = 0.2 * a + 0.3 * b + 0.5 * c;
  points.row(2) = Eigen::RowVector3d(0.1, 0.2, 0.3);
  const Eigen::MatrixXd out = mean_value_interpolate(mesh, values, points);
  CHECK(out(0, 0) == Approx(values(7, 0)).margin(1e-12));
  CHECK(out(1, 0) ==
        Approx(0.2 * values(mesh.F(5, 0), 0) + 0.3 * values(mesh.F(5, 1), 0) + 0.5 * values(mesh.F(5, 2), 0)).margin(1e-9));
  // Interpolated inside, within the range of the vertex values.
  CHECK(out(2, 0) > values.minCoeff());
  CHECK(out(2, 0) < values.maxCoeff());
}

TEST_CASE("template Shepard interpolation reproduces constants and takes sample values at samples") {
  Rng rng(5);
  Vertices samples(300, 3), points(50, 3);
  for (Eigen::Index i = 0; i < samples.rows(); ++i)
    samples.row(i) = Eigen::RowVector3d(rng.uniform(), rng.uniform(), rng.uniform());
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    points.row(i) = Eigen::RowVector3d(rng.uniform(), rng.uniform(), rng.uniform()) * 2.0;
  points.row(0) = samples.row(17);
  Eigen::MatrixXd values = Eigen::MatrixXd::Constant(samples.rows(), 2, 3.75);
  for (Eigen::Index i = 0; i < samples.rows(); ++i) values(i, 1) = samples(i, 0);  // linear: not reproduced
  for (const double alpha : {1.0, 2.0, 3.0}) {
    INFO("alpha " << alpha);
    const Eigen::MatrixXd out = shepard_interpolate(samples, values, points, alpha);
    CHECK((out.col(0).array() - 3.75).abs().maxCoeff() < 1e-12);
    CHECK(out(0, 1) == samples(17, 0));
    double worst = 0.0;
    for (Eigen::Index q = 1; q < points.rows(); ++q) worst = std::max(worst, std::abs(out(q, 1) - points(q, 0)));
    CHECK(worst > 0.05);  // zeroth-order precision only
  }
}

TEST_CASE("template Shepard interpolation of one column with alpha 2 is the one-point-at-a-time sum bit for bit") {
  // The eight-lane path against the definition, evaluated here one point at a time, in the same
  // order: a point count that is no multiple of 8, a point on a sample, one next to it.
  Rng rng(11);
  Vertices samples(1000, 3), points(61, 3);
  for (Eigen::Index i = 0; i < samples.rows(); ++i)
    samples.row(i) = Eigen::RowVector3d(rng.uniform(), rng.uniform(), rng.uniform());
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    points.row(i) = Eigen::RowVector3d(rng.uniform(), rng.uniform(), rng.uniform()) * 1.5;
  points.row(9) = samples.row(400);
  points.row(10) = samples.row(400) + Eigen::RowVector3d(1e-9, 0.0, 0.0);
  Eigen::MatrixXd values(samples.rows(), 1);
  for (Eigen::Index i = 0; i < samples.rows(); ++i) values(i, 0) = std::sin(7.0 * samples(i, 0)) + samples(i, 2);
  const Eigen::MatrixXd out = shepard_interpolate(samples, values, points, 2.0);
  REQUIRE(out.rows() == points.rows());
  CHECK(out(9, 0) == values(400, 0));
  // Two columns take the one-point-at-a-time path.
  Eigen::MatrixXd twice(samples.rows(), 2);
  twice << values, values;
  const Eigen::MatrixXd reference = shepard_interpolate(samples, twice, points, 2.0);
  for (Eigen::Index q = 0; q < points.rows(); ++q) {
    INFO("point " << q);
    CHECK(out(q, 0) == reference(q, 0));
  }
}

TEST_CASE("template decimation keeps input vertices and a closed genus-0 surface") {
  const TriangleSoup sphere = icosphere(4);  // 2562 vertices
  const TriangleSoup small = decimated(sphere, 500);
  CHECK(small.V.rows() <= 500);
  CHECK(small.V.rows() >= 450);
  CHECK(small.F.rows() == 2 * small.V.rows() - 4);  // Euler: closed genus 0
  std::set<std::tuple<double, double, double>> input;
  for (Eigen::Index i = 0; i < sphere.V.rows(); ++i) input.emplace(sphere.V(i, 0), sphere.V(i, 1), sphere.V(i, 2));
  for (Eigen::Index i = 0; i < small.V.rows(); ++i) CHECK(input.count({small.V(i, 0), small.V(i, 1), small.V(i, 2)}) == 1);
  CHECK(decimated(sphere, 5000).V.rows() == sphere.V.rows());
  // The input index of each kept vertex: another frame of this mesh shown with those vertices.
  std::vector<int> kept;
  const TriangleSoup again = decimated(sphere, 500, &kept);
  REQUIRE(kept.size() == static_cast<std::size_t>(again.V.rows()));
  for (std::size_t i = 0; i < kept.size(); ++i) CHECK(again.V.row(static_cast<Eigen::Index>(i)) == sphere.V.row(kept[i]));
  CHECK(std::set<int>(kept.begin(), kept.end()).size() == kept.size());
}
