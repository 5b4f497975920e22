// Mean-value interpolation: the hierarchical far-field evaluation against the exact one (every
// triangle by Ju, Schaefer, Warren 2005) on closed meshes, at points inside, outside, near and on
// the surface; linear precision and the Lagrange property of the fast path; thread-count
// determinism; option checks.
#include <tbb/global_control.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/geometry/mean_value_coordinates.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "template_test_shapes.hpp"
#include "test_support.hpp"

using namespace seqsim;

namespace {

MeanValueOptions exact_options() {
  MeanValueOptions o;
  o.far_field = 0.0;
  return o;
}

/// Closed test meshes of a few thousand triangles, so that the far field has clusters to use.
std::vector<test::NamedShape> mvc_shapes() {
  return {
      {"icosphere", icosphere(4)},
      {"box", box(Eigen::Vector3d(2.0, 1.0, 0.6), 16)},
      {"torus", torus(1.0, 0.35, 64, 32)},
      {"blob", test::template_blob()},
      {"bent torus", test::template_bent_torus()},
  };
}

/// Points around \p mesh: uniform in 1.6 x its bounding box (inside and outside), face centroids
/// pushed off the surface by 1e-3 and 1e-2 of its size either way, vertices, points on faces, and
/// far points.
Vertices probe_points(const TriangleSoup& mesh, std::uint64_t seed) {
  Rng rng(seed);
  const Eigen::RowVector3d lo = mesh.V.colwise().minCoeff(), hi = mesh.V.colwise().maxCoeff();
  const Eigen::RowVector3d centre = 0.5 * (lo + hi), half = 0.8 * (hi - lo);
  const double size = (hi - lo).norm();
  std::vector<Eigen::RowVector3d> p;
  for (int i = 0; i < 150; ++i)
    p.push_back(centre + Eigen::RowVector3d(half.x() * (2 * rng.uniform() - 1), half.y() * (2 * rng.uniform() - 1),
                                            half.z() * (2 * rng.uniform() - 1)));
  for (int i = 0; i < 60; ++i) {
    const auto f = static_cast<Eigen::Index>(rng.uniform() * static_cast<double>(mesh.F.rows())) % mesh.F.rows();
    const Eigen::RowVector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    const Eigen::RowVector3d n = (b - a).cross(c - a).normalized();
    const double offset = (i % 4 < 2 ? 1e-3 : 1e-2) * size * (i % 2 ? 1.0 : -1.0);
    p.push_back((a + b + c) / 3.0 + offset * n);
    if (i % 10 == 0) p.push_back(0.2 * a + 0.5 * b + 0.3 * c);  // on the face
    if (i % 10 == 5) p.push_back(a);                            // at a vertex
  }
  for (const double far : {1.5, 3.0, 10.0}) p.push_back(centre + far * size * Eigen::RowVector3d(0.6, -0.48, 0.64));
  Vertices out(static_cast<Eigen::Index>(p.size()), 3);
  for (std::size_t i = 0; i < p.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = p[i];
  return out;
}

/// Columns: a smooth non-linear function, a distance to a point (the template family's default
/// feature is the distance to the centre) and a rough one (a different pseudo-random value at every vertex).
Eigen::MatrixXd test_values(const TriangleSoup& mesh) {
  Rng rng(11);
  Eigen::MatrixXd values(mesh.V.rows(), 3);
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) {
    const Eigen::RowVector3d p = mesh.V.row(i);
    values(i, 0) = std::sin(3.0 * p.x()) + p.y() * p.y() - 0.5 * p.z();
    values(i, 1) = (p - Eigen::RowVector3d(0.2, 0.1, 0.0)).norm();
    values(i, 2) = rng.uniform();
  }
  return values;
}

/// The largest error of each column over the points, relative to the column's range of values.
Eigen::RowVectorXd relative_errors(const Eigen::MatrixXd& fast, const Eigen::MatrixXd& exact, const Eigen::MatrixXd& values) {
  const Eigen::RowVectorXd range = values.colwise().maxCoeff() - values.colwise().minCoeff();
  return (fast - exact).cwiseAbs().colwise().maxCoeff().cwiseQuotient(range);
}

}  // namespace

/// Largest relative errors (over the columns) at the points before the last three (inside, near,
/// on the surface) and at the last three (1.5, 3 and 10 sizes away).
std::pair<double, double> near_and_far_errors(const Eigen::MatrixXd& fast, const Eigen::MatrixXd& exact,
                                              const Eigen::MatrixXd& values) {
  const Eigen::Index n = fast.rows() - 3;
  return {relative_errors(fast.topRows(n), exact.topRows(n), values).maxCoeff(),
          relative_errors(fast.bottomRows(3), exact.bottomRows(3), values).maxCoeff()};
}

// Bounds on the error relative to the range of values at the default opening ratio (0.4), about
// three times the largest measured (printed on failure): 6e-4 inside, near and on the surface,
// 6e-3 far outside, where the values extrapolate to several times their range.
constexpr double near_bound = 2e-3, far_bound = 2e-2;

TEST_CASE("mean-value far field agrees with the exact evaluation on closed meshes") {
  const MeanValueOptions fast;  // the defaults
  for (const auto& [name, mesh] : mvc_shapes()) {
    INFO(name << ", " << mesh.F.rows() << " faces");
    const Eigen::MatrixXd values = test_values(mesh);
    const Vertices points = probe_points(mesh, 3);
    const Eigen::MatrixXd exact = mean_value_interpolate(mesh, values, points, exact_options());
    const Eigen::MatrixXd approximate = mean_value_interpolate(mesh, values, points, fast);
    const auto [near, far] = near_and_far_errors(approximate, exact, values);
    INFO("relative errors near " << near << ", far " << far);
    CHECK(near <= near_bound);
    CHECK(far <= far_bound);
    CHECK(near > 0.0);  // the far field was used
  }
}

TEST_CASE("mean-value far field: the error falls with the opening ratio") {
  const TriangleSoup mesh = test::template_blob();
  const Eigen::MatrixXd values = test_values(mesh);
  const Vertices points = probe_points(mesh, 5);
  const Eigen::MatrixXd exact = mean_value_interpolate(mesh, values, points, exact_options());
  double previous = HUGE_VAL;
  for (const double theta : {0.8, 0.4, 0.2}) {
    INFO("theta " << theta);
    MeanValueOptions options;
    options.far_field = theta;
    const double error = relative_errors(mean_value_interpolate(mesh, values, points, options), exact, values).maxCoeff();
    INFO("error " << error);
    CHECK(error < previous / 3.0);
    previous = error;
  }
}

TEST_CASE("mean-value far field keeps linear precision within its bound, constants exactly") {
  const MeanValueOptions fast;
  for (const auto& [name, mesh] : mvc_shapes()) {
    INFO(name);
    Eigen::MatrixXd values(mesh.V.rows(), 2);
    for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) {
      const Eigen::RowVector3d p = mesh.V.row(i);
      values(i, 0) = 1.0 + p.x() + 2.0 * p.y() - 3.0 * p.z();
      values(i, 1) = 0.25;
    }
    const Vertices points = probe_points(mesh, 7);
    const Eigen::MatrixXd out = mean_value_interpolate(mesh, values, points, fast);
    const double range = values.col(0).maxCoeff() - values.col(0).minCoeff();
    double near = 0.0, far = 0.0;
    for (Eigen::Index q = 0; q < points.rows(); ++q) {
      const Eigen::RowVector3d p = points.row(q);
      const double error = std::abs(out(q, 0) - (1.0 + p.x() + 2.0 * p.y() - 3.0 * p.z())) / range;
      (q < points.rows() - 3 ? near : far) = std::max(q < points.rows() - 3 ? near : far, error);
    }
    INFO("relative errors near " << near << ", far " << far);
    CHECK(near <= near_bound);
    CHECK(far <= far_bound);
    CHECK((out.col(1).array() - 0.25).abs().maxCoeff() == 0.0);  // the column less its mid-range is zero
  }
}

TEST_CASE("mean-value far field: vertex values at vertices, barycentric values on faces") {
  const TriangleSoup mesh = icosphere(4);
  Eigen::MatrixXd values(mesh.V.rows(), 1);
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) values(i, 0) = std::sin(3.0 * mesh.V(i, 0)) + mesh.V(i, 1) * mesh.V(i, 1);
  Vertices points(2, 3);
  points.row(0) = mesh.V.row(1234);
  const Eigen::RowVector3d a = mesh.V.row(mesh.F(4000, 0)), b = mesh.V.row(mesh.F(4000, 1)), c = mesh.V.row(mesh.F(4000, 2));
  points.row(1) = 0.2 * a + 0.3 * b + 0.5 * c;
  const Eigen::MatrixXd out = mean_value_interpolate(mesh, values, points);
  CHECK(out(0, 0) == values(1234, 0));
  CHECK(out(1, 0) == Approx(0.2 * values(mesh.F(4000, 0), 0) + 0.3 * values(mesh.F(4000, 1), 0) +
                            0.5 * values(mesh.F(4000, 2), 0))
                         .margin(1e-9));
}

TEST_CASE("mean-value interpolation gives the same bits for any number of threads") {
  const TriangleSoup mesh = test::template_bent_torus();
  const Eigen::MatrixXd values = test_values(mesh);
  const Vertices points = probe_points(mesh, 9);
  for (const double theta : {0.0, 0.4}) {
    MeanValueOptions options;
    options.far_field = theta;
    std::vector<Eigen::MatrixXd> results;
    for (const int threads : {1, 2, 5}) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
      results.push_back(mean_value_interpolate(mesh, values, points, options));
    }
    INFO("theta " << theta);
    CHECK((results[0].array() == results[1].array()).all());
    CHECK((results[0].array() == results[2].array()).all());
  }
}

TEST_CASE("mean-value interpolation rejects a far-field ratio below 0 or not below 1") {
  const TriangleSoup mesh = icosphere(1);
  const Eigen::MatrixXd values = Eigen::MatrixXd::Ones(mesh.V.rows(), 1);
  const Vertices points = Vertices::Zero(1, 3);
  for (const double theta : {-0.1, 1.0, std::nan("")}) {
    MeanValueOptions o;
    o.far_field = theta;
    CHECK_THROWS_AS(mean_value_interpolate(mesh, values, points, o), OptionError);
  }
}
