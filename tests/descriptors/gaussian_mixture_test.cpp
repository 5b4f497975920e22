// GMM EM, Fisher Vector and Super Vector: monotone likelihood, recovery of known mixtures,
// sizes 2DK and K(D+1), a hand-computed tiny example, weights, determinism, the blocked sums of
// the moments and of the EM statistics.

#include <catch2/catch.hpp>
#include <cmath>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/descriptors/gaussian_mixture.hpp"

using namespace seqsim;

namespace {

/// Standard normal by Box-Muller from the deterministic generator.
double normal(Rng& rng) {
  const double u = std::max(rng.uniform(), 1e-300), v = rng.uniform();
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * M_PI * v);
}

/// n samples in 2-D: 30% around (-5, 1) with sd (1, 0.5), 70% around (4, -2) with sd (0.5, 1.5).
Eigen::MatrixXd two_gaussians(int n, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd X(n, 2);
  for (int i = 0; i < n; ++i) {
    if (rng.uniform() < 0.3) X.row(i) << -5.0 + normal(rng), 1.0 + 0.5 * normal(rng);
    else X.row(i) << 4.0 + 0.5 * normal(rng), -2.0 + 1.5 * normal(rng);
  }
  return X;
}

}  // namespace

TEST_CASE("EM never lowers the likelihood and recovers two well-separated Gaussians") {
  const Eigen::MatrixXd X = two_gaussians(4000, 11);
  GmmOptions options;
  options.components = 2;
  options.tolerance = 1e-12;
  const GmmFit fit = fit_gaussian_mixture(X, Eigen::VectorXd(), options);
  REQUIRE(fit.log_likelihood.size() >= 2);
  for (std::size_t i = 1; i < fit.log_likelihood.size(); ++i) CHECK(fit.log_likelihood[i] >= fit.log_likelihood[i - 1] - 1e-12);
  const GaussianMixture& g = fit.mixture;
  const Eigen::Index small = g.means(0, 0) < g.means(1, 0) ? 0 : 1, large = 1 - small;
  CHECK(g.weights[small] == Approx(0.3).margin(0.03));
  CHECK(g.means(small, 0) == Approx(-5.0).margin(0.1));
  CHECK(g.means(small, 1) == Approx(1.0).margin(0.1));
  CHECK(g.means(large, 0) == Approx(4.0).margin(0.1));
  CHECK(std::sqrt(g.variances(small, 1)) == Approx(0.5).epsilon(0.1));
  CHECK(std::sqrt(g.variances(large, 1)) == Approx(1.5).epsilon(0.1));
  CHECK(fit.log_likelihood.back() == Approx(gmm_mean_log_likelihood(g, X, Eigen::VectorXd())));
}

TEST_CASE("EM is monotone with many components and sample weights too, and deterministic") {
  const Eigen::MatrixXd X = two_gaussians(1500, 5);
  Eigen::VectorXd w(X.rows());
  for (Eigen::Index i = 0; i < w.size(); ++i) w[i] = 0.5 + (i % 7) / 7.0;
  GmmOptions options;
  options.components = 9;
  options.max_iterations = 60;
  options.tolerance = 0.0;
  const GmmFit fit = fit_gaussian_mixture(X, w, options);
  CHECK(fit.iterations == 60);
  for (std::size_t i = 1; i < fit.log_likelihood.size(); ++i) CHECK(fit.log_likelihood[i] >= fit.log_likelihood[i - 1] - 1e-12);
  const GmmFit again = fit_gaussian_mixture(X, w, options);
  CHECK(again.mixture.means == fit.mixture.means);
  options.seed = 2;
  CHECK(fit_gaussian_mixture(X, w, options).mixture.means != fit.mixture.means);
}

TEST_CASE("Fisher and Super vectors have sizes 2DK and K(D+1)") {
  const Eigen::MatrixXd X = two_gaussians(300, 3);
  GmmOptions options;
  options.components = 5;
  const GaussianMixture g = fit_gaussian_mixture(X, Eigen::VectorXd(), options).mixture;
  CHECK(fisher_vector(g, X, Eigen::VectorXd(), false).size() == 2 * 2 * 5);
  CHECK(super_vector(g, X, Eigen::VectorXd(), 1.0, false).size() == 5 * (2 + 1));
  const Eigen::VectorXd improved = fisher_vector(g, X, Eigen::VectorXd(), true);
  CHECK(improved.norm() == Approx(1.0));
  CHECK(super_vector(g, X, Eigen::VectorXd(), 1.0, true).norm() == Approx(1.0));
}

TEST_CASE("Fisher and Super vectors match a hand-computed example") {
  // K = 2, D = 1: w = (1/2, 1/2), mu = (0, 2), sigma = 1; samples 0, 1, 2 with weight 1/3 each.
  GaussianMixture g;
  g.weights = Eigen::Vector2d(0.5, 0.5);
  g.means = Eigen::MatrixXd(2, 1);
  g.means << 0.0, 2.0;
  g.variances = Eigen::MatrixXd::Ones(2, 1);
  Eigen::MatrixXd X(3, 1);
  X << 0.0, 1.0, 2.0;
  // Posterior of component 1 at x: 1 / (1 + exp(-(x - mu2)^2/2 + (x - mu1)^2/2)) = 1 / (1 + e^{2x - 2}).
  const double a = 1.0 / (1.0 + std::exp(-2.0));  // at x = 0
  const double gamma1[3] = {a, 0.5, 1.0 - a}, gamma2[3] = {1.0 - a, 0.5, a};
  double u1 = 0, u2 = 0, v1 = 0, v2 = 0, p1 = 0, p2 = 0, s1 = 0, s2 = 0;
  for (int t = 0; t < 3; ++t) {
    const double x = X(t, 0);
    u1 += gamma1[t] * (x - 0.0) / 3.0;
    u2 += gamma2[t] * (x - 2.0) / 3.0;
    v1 += gamma1[t] * ((x - 0.0) * (x - 0.0) - 1.0) / 3.0;
    v2 += gamma2[t] * ((x - 2.0) * (x - 2.0) - 1.0) / 3.0;
    p1 += gamma1[t] / 3.0;
    p2 += gamma2[t] / 3.0;
    s1 += gamma1[t] * (x - 0.0) / 3.0;
    s2 += gamma2[t] * (x - 2.0) / 3.0;
  }
  const Eigen::VectorXd fv = fisher_vector(g, X, Eigen::VectorXd(), false);
  REQUIRE(fv.size() == 4);
  CHECK(fv[0] == Approx(u1 / std::sqrt(0.5)));
  CHECK(fv[1] == Approx(u2 / std::sqrt(0.5)));
  CHECK(fv[2] == Approx(v1 / std::sqrt(1.0)));
  CHECK(fv[3] == Approx(v2 / std::sqrt(1.0)));
  const Eigen::VectorXd sv = super_vector(g, X, Eigen::VectorXd(), 3.0, false);
  REQUIRE(sv.size() == 4);
  CHECK(sv[0] == Approx(3.0 * std::sqrt(p1)));
  CHECK(sv[1] == Approx(s1 / std::sqrt(p1)));
  CHECK(sv[2] == Approx(3.0 * std::sqrt(p2)));
  CHECK(sv[3] == Approx(s2 / std::sqrt(p2)));
  // By symmetry the two components mirror each other.
  CHECK(fv[0] == Approx(-fv[1]));
  CHECK(fv[2] == Approx(fv[3]));
}

TEST_CASE("a sample weight of 2 is the same as the sample given twice") {
  const Eigen::MatrixXd X = two_gaussians(50, 9);
  GmmOptions options;
  options.components = 3;
  const GaussianMixture g = fit_gaussian_mixture(X, Eigen::VectorXd(), options).mixture;
  Eigen::VectorXd w = Eigen::VectorXd::Ones(50);
  w[0] = 2.0;
  Eigen::MatrixXd doubled(51, 2);
  doubled << X, X.row(0);
  CHECK((fisher_vector(g, X, w, false) - fisher_vector(g, doubled, Eigen::VectorXd(), false)).norm() < 1e-12);
  CHECK((super_vector(g, X, w, 1.0, false) - super_vector(g, doubled, Eigen::VectorXd(), 1.0, false)).norm() < 1e-12);
}

TEST_CASE("posterior moments, summed over blocks of samples, equal their definition") {
  // More samples than one block of the summation (128) and a partial last block.
  const int n = 1037;
  const Eigen::MatrixXd X = two_gaussians(n, 21);
  GmmOptions options;
  options.components = 4;
  const GaussianMixture g = fit_gaussian_mixture(X, Eigen::VectorXd(), options).mixture;
  Rng rng(5);
  Eigen::VectorXd w(n);
  for (int t = 0; t < n; ++t) w[t] = 0.5 + rng.uniform();
  const Eigen::VectorXd p = w / w.sum();
  const Eigen::MatrixXd gamma = gmm_posteriors(g, X);
  const Eigen::RowVectorXd m = p.transpose() * X;
  Eigen::VectorXd s0 = Eigen::VectorXd::Zero(4);
  Eigen::MatrixXd s1 = Eigen::MatrixXd::Zero(4, 2), s2 = s1;
  for (int t = 0; t < n; ++t)
    for (int k = 0; k < 4; ++k) {
      const double weight = p[t] * gamma(t, k);
      s0[k] += weight;
      s1.row(k) += weight * (X.row(t) - m);
      s2.row(k) += weight * (X.row(t) - m).cwiseAbs2();
    }
  const PosteriorMoments moments = posterior_moments(g, X, w);
  CHECK((moments.s0 - s0).cwiseAbs().maxCoeff() < 1e-13);
  CHECK((moments.s1 - s1).cwiseAbs().maxCoeff() < 1e-12 * s1.cwiseAbs().maxCoeff());
  CHECK((moments.s2 - s2).cwiseAbs().maxCoeff() < 1e-12 * s2.cwiseAbs().maxCoeff());
  CHECK((moments.centred_means - (g.means.rowwise() - m)).cwiseAbs().maxCoeff() == 0.0);
  CHECK_THROWS_AS(posterior_moments(g, Eigen::MatrixXd::Ones(10, 3), Eigen::VectorXd()), NumericalError);
}

TEST_CASE("an EM step, its statistics summed over blocks of samples, is the M-step of its definition") {
  // More samples than one block of the summation (128) and a partial last block.
  const int n = 1037, k = 3;
  const Eigen::MatrixXd X = two_gaussians(n, 8);
  Rng rng(9);
  Eigen::VectorXd w(n);
  for (int t = 0; t < n; ++t) w[t] = 0.5 + rng.uniform();
  const Eigen::VectorXd p = w / w.sum();
  GmmOptions options;
  options.components = k;
  options.max_iterations = 0;
  const GmmFit start = fit_gaussian_mixture(X, w, options);
  options.max_iterations = 1;
  const GmmFit step = fit_gaussian_mixture(X, w, options);
  REQUIRE(step.log_likelihood.size() == 2);
  CHECK(step.log_likelihood[0] == Approx(gmm_mean_log_likelihood(start.mixture, X, w)).epsilon(1e-13));
  CHECK(step.log_likelihood[1] == Approx(gmm_mean_log_likelihood(step.mixture, X, w)).epsilon(1e-13));

  const Eigen::MatrixXd gamma = gmm_posteriors(start.mixture, X);
  for (int c = 0; c < k; ++c) {
    double mass = 0.0;
    Eigen::RowVector2d first = Eigen::RowVector2d::Zero(), second = Eigen::RowVector2d::Zero();
    for (int t = 0; t < n; ++t) {
      const double r = p[t] * gamma(t, c);
      mass += r;
      first += r * X.row(t);
      second += r * X.row(t).cwiseAbs2();
    }
    const Eigen::RowVector2d mean = first / mass, variance = second / mass - mean.cwiseAbs2();
    CHECK(step.mixture.weights[c] == Approx(mass).epsilon(1e-12));  // the masses sum to 1
    CHECK((step.mixture.means.row(c) - mean).cwiseAbs().maxCoeff() < 1e-12 * mean.cwiseAbs().maxCoeff());
    CHECK((step.mixture.variances.row(c) - variance).cwiseAbs().maxCoeff() < 1e-11 * variance.maxCoeff());
  }
}

TEST_CASE("the GMM rejects bad input") {
  CHECK_THROWS_AS(fit_gaussian_mixture(Eigen::MatrixXd(0, 3), Eigen::VectorXd()), NumericalError);
  Eigen::MatrixXd X = Eigen::MatrixXd::Ones(4, 2);
  X(1, 1) = std::nan("");
  CHECK_THROWS_AS(fit_gaussian_mixture(X, Eigen::VectorXd()), NumericalError);
  // Constant data: the variance floor keeps it finite.
  GmmOptions options;
  options.components = 2;
  const GmmFit fit = fit_gaussian_mixture(Eigen::MatrixXd::Ones(10, 3), Eigen::VectorXd(), options);
  CHECK(fit.mixture.variances.allFinite());
  CHECK(fit.mixture.variances.minCoeff() > 0.0);
}
