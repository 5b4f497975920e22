#include <catch2/catch.hpp>
#include <cmath>

#include "descriptor_checks.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/descriptors/spherical_harmonics.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "test_support.hpp"
#include "volume_test_shapes.hpp"

using namespace seqsim;

namespace {

Eigen::VectorXd in_run(const Descriptor& descriptor, const TriangleSoup& mesh, const TriangleSoup& first) {
  const FrameContext frame(mesh, 0, 7, RunContext::from_first_frame(first));
  return descriptor.compute(frame);
}

Eigen::Vector3d random_direction(Rng& rng) {
  const double z = 2.0 * rng.uniform() - 1.0, phi = 2.0 * M_PI * rng.uniform();
  const double s = std::sqrt(1.0 - z * z);
  return {s * std::cos(phi), s * std::sin(phi), z};
}

}  // namespace

TEST_CASE("real spherical harmonics obey the addition theorem and are orthonormal") {
  Rng rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d u = random_direction(rng), v = random_direction(rng);
    const Eigen::VectorXd Yu = real_spherical_harmonics(u, 12), Yv = real_spherical_harmonics(v, 12);
    for (int l = 0; l < 12; ++l) {
      // sum_m Y_lm(u) Y_lm(v) = (2l + 1) / (4 pi) P_l(u . v); P_l by Bonnet's recursion.
      const double t = u.dot(v);
      double p0 = 1.0, p1 = t, pl = l == 0 ? 1.0 : t;
      for (int k = 2; k <= l; ++k) {
        pl = ((2.0 * k - 1.0) * t * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = pl;
      }
      INFO("l = " << l);
      CHECK(Yu.segment(l * l, 2 * l + 1).dot(Yv.segment(l * l, 2 * l + 1)) ==
            Approx((2.0 * l + 1.0) / (4.0 * M_PI) * pl).margin(1e-12));
    }
  }
  // Orthonormality by quadrature: Gauss-Legendre in cos(theta) x uniform in phi is exact here.
  const int n_theta = 16, n_phi = 32;
  std::vector<double> nodes(n_theta), weights(n_theta);
  for (int i = 0; i < n_theta; ++i) {  // Newton on P_n
    double x = std::cos(M_PI * (i + 0.75) / (n_theta + 0.5)), dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n_theta; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n_theta * (x * p1 - p0) / (x * x - 1.0);
      x -= p1 / dp;
    }
    nodes[static_cast<std::size_t>(i)] = x;
    weights[static_cast<std::size_t>(i)] = 2.0 / ((1.0 - x * x) * dp * dp);
  }
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(64, 64);
  for (int i = 0; i < n_theta; ++i)
    for (int j = 0; j < n_phi; ++j) {
      const double z = nodes[static_cast<std::size_t>(i)], s = std::sqrt(1.0 - z * z), phi = 2.0 * M_PI * j / n_phi;
      const Eigen::VectorXd Y = real_spherical_harmonics(Eigen::Vector3d(s * std::cos(phi), s * std::sin(phi), z), 8);
      gram += weights[static_cast<std::size_t>(i)] * (2.0 * M_PI / n_phi) * Y * Y.transpose();
    }
  CHECK((gram - Eigen::MatrixXd::Identity(64, 64)).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("spherical harmonic band energies of a point set are exactly rotation invariant") {
  Rng rng(11);
  WeightedPoints points;
  points.points.resize(3000, 3);
  points.weights.resize(3000);
  for (Eigen::Index i = 0; i < 3000; ++i) {
    points.points.row(i) = (random_direction(rng) * (0.2 + rng.uniform())).transpose();
    points.points(i, 0) *= 1.5;  // anisotropic, so that the higher bands are not zero
    points.weights[i] = 1.0 / 3000;
  }
  points.centre = Eigen::Vector3d(0.1, 0.0, -0.05);
  const Eigen::VectorXd e = spherical_harmonic_energies(points, 6, 1.5, 10);
  const Eigen::VectorXd r =
      spherical_harmonic_energies(rotated_about_centre(points, test::some_rotation(1.1)), 6, 1.5, 10);
  CHECK((e - r).cwiseAbs().maxCoeff() < 1e-13);
  CHECK(e.tail(9).maxCoeff() > 1e-3);
}

TEST_CASE("spherical harmonic descriptor of a ball has only the constant band, in closed form") {
  // Volume fraction in shell [r1, r2] of a unit ball is r2^3 - r1^3 (shells 0.12 R wide, see the
  // volume-shell test); a uniform function on each shell has energy mass x Y_00 = mass / sqrt(4 pi).
  SphericalHarmonicsParameters coarse;  // a ball fills its box: 32 voxels x 2^3 samples suffice here
  coarse.volume.voxels = 32;
  coarse.volume.subsamples = 2;
  const SphericalHarmonicsDescriptor sh(coarse);
  const Eigen::VectorXd d = test::describe_frame(sh, icosphere(4, 1.0));
  REQUIRE(d.size() == 100);
  for (int s = 0; s < 10; ++s) {
    const double r1 = std::min(1.0, 0.12 * s), r2 = std::min(1.0, 0.12 * (s + 1));
    INFO("shell " << s);
    CHECK(d[s * 10] == Approx((r2 * r2 * r2 - r1 * r1 * r1) / std::sqrt(4.0 * M_PI)).margin(2e-3));
    CHECK(d.segment(s * 10 + 1, 9).maxCoeff() < 0.05 * d[s * 10] + 1e-4);
  }
}

TEST_CASE("spherical harmonic descriptor is unchanged by arbitrary 3D rotations and translations") {
  const SphericalHarmonicsDescriptor sh;
  const TriangleSoup shape = test::tripod_in_general_position();
  const Eigen::VectorXd base = in_run(sh, shape, shape);
  const double apart = sh.distance(base, in_run(sh, test::tripod_in_general_position(1.2), shape));
  CHECK(apart > 0.005);
  for (double angle : {0.4, 1.3, 2.9}) {
    const double d = sh.distance(
        base, in_run(sh, transformed(shape, test::some_rotation(angle), Eigen::Vector3d(0.7, -3, 1)), shape));
    INFO("angle " << angle << ": rotated " << d << ", different shape " << apart);
    CHECK(d < 0.1 * apart);
  }
}
