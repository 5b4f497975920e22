// seqsim's Lanczos iteration: the tridiagonal eigenvalues and last components against Eigen's
// full decomposition, the largest eigenpairs of operators with known spectra in a non-uniform
// inner product, determinism, and the cases where it must report no convergence.

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "seqsim/core/random.hpp"
#include "seqsim/geometry/lanczos.hpp"

using namespace seqsim;

namespace {

/// A = B^-1 M with M symmetric: self-adjoint in the inner product diag(b).
struct DenseOperator {
  Eigen::MatrixXd M;
  Eigen::VectorXd b;
  LinearOperator apply() const {
    return [this](const double* x, double* y) {
      Eigen::Map<Eigen::VectorXd>(y, b.size()) =
          (M * Eigen::Map<const Eigen::VectorXd>(x, b.size())).cwiseQuotient(b);
    };
  }
};

/// An operator with eigenvalues theta_i = 1 / (i + 1 + 0.3 sin i), i < n (a shift-invert-like
/// spectrum: the largest far apart, the rest crowding towards 0), random eigenvectors, and a
/// positive b spanning four orders of magnitude.
DenseOperator shift_invert_like(Eigen::Index n, Eigen::VectorXd& theta) {
  Rng rng(7);
  DenseOperator op;
  op.b.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) op.b[i] = std::pow(10.0, -4.0 * rng.uniform());
  Eigen::MatrixXd G(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) G(i, j) = rng.uniform() - 0.5;
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(G);
  const Eigen::MatrixXd Q = qr.householderQ();
  theta.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) theta[i] = 1.0 / (static_cast<double>(i) + 1.0 + 0.3 * std::sin(static_cast<double>(i)));
  // B^1/2 A B^-1/2 = Q diag(theta) Q^T, so M = B A = B^1/2 Q diag(theta) Q^T B^1/2.
  const Eigen::VectorXd root = op.b.cwiseSqrt();
  op.M = root.asDiagonal() * Q * theta.asDiagonal() * Q.transpose() * root.asDiagonal();
  op.M = 0.5 * (op.M + op.M.transpose());
  std::sort(theta.data(), theta.data() + n, std::greater<double>());
  return op;
}

}  // namespace

TEST_CASE("the tridiagonal eigenvalues and last components agree with a full decomposition") {
  Rng rng(3);
  for (const Eigen::Index m : {1, 2, 7, 60, 200}) {
    Eigen::VectorXd d(m), e(std::max<Eigen::Index>(m - 1, 0));
    for (Eigen::Index i = 0; i < m; ++i) d[i] = 4.0 * rng.uniform() - 1.0;
    for (Eigen::Index i = 0; i + 1 < m; ++i) e[i] = rng.uniform() - 0.5;
    if (m > 10) e[m / 2] = 0.0;  // a split into two blocks
    INFO("m = " << m);
    Eigen::VectorXd values, last;
    REQUIRE(tridiagonal_eigenvalues_and_last_components(d, e, values, last));
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> full;
    full.computeFromTridiagonal(d, e, Eigen::ComputeEigenvectors);
    std::vector<Eigen::Index> order(static_cast<std::size_t>(m));
    for (Eigen::Index i = 0; i < m; ++i) order[static_cast<std::size_t>(i)] = i;
    std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return values[a] < values[b]; });
    for (Eigen::Index i = 0; i < m; ++i) {
      const Eigen::Index mine = order[static_cast<std::size_t>(i)];
      CHECK(std::abs(values[mine] - full.eigenvalues()[i]) < 1e-13 * 4.0);
      CHECK(std::abs(std::abs(last[mine]) - std::abs(full.eigenvectors()(m - 1, i))) < 1e-10);
    }
  }
}

TEST_CASE("Lanczos finds the largest eigenpairs of a shift-invert-like operator in a non-uniform inner product") {
  const Eigen::Index n = 400, wanted = 40;
  Eigen::VectorXd theta;
  const DenseOperator op = shift_invert_like(n, theta);
  LanczosOptions options;
  options.wanted = wanted;
  options.selective = GENERATE(false, true);
  INFO("selective reorthogonalisation: " << options.selective);
  const LanczosResult result = lanczos_largest(op.apply(), op.b, options);
  REQUIRE(result.converged);
  CHECK(result.steps <= 3 * wanted + 16);
  CHECK(result.reorthogonalizations > 0);               // orthogonality is lost and restored ...
  CHECK(result.reorthogonalizations < result.steps);    // ... but not at every step
  REQUIRE(result.values.size() == wanted);
  for (Eigen::Index i = 0; i < wanted; ++i) CHECK(std::abs(result.values[i] - theta[i]) < 1e-10 * theta[0]);
  // Orthonormal in the inner product, each vector an eigenvector: || A x - theta x ||_b small.
  const Eigen::MatrixXd gram = result.vectors.transpose() * op.b.asDiagonal() * result.vectors;
  CHECK((gram - Eigen::MatrixXd::Identity(wanted, wanted)).cwiseAbs().maxCoeff() < 1e-13);
  for (Eigen::Index i = 0; i < wanted; ++i) {
    const Eigen::VectorXd x = result.vectors.col(i);
    const Eigen::VectorXd r = op.M * x - result.values[i] * op.b.cwiseProduct(x);  // b (A x - theta x)
    CHECK(std::sqrt(r.cwiseAbs2().dot(op.b.cwiseInverse())) < 1e-8 * theta[0]);
  }
  // The same operator and options give the same bits.
  const LanczosResult again = lanczos_largest(op.apply(), op.b, options);
  CHECK(again.values == result.values);
  CHECK(again.vectors == result.vectors);
}

TEST_CASE("ranked by -1/theta, Lanczos finds the smallest lambda of a shift-invert operator with the shift inside the spectrum") {
  // theta_i = 1 / (lambda_i - sigma) for lambda_i = i + 1 + 0.3 sin i and sigma = 20.5: the 40
  // smallest lambda lie on both sides of sigma, at both ends of the operator's spectrum.
  const Eigen::Index n = 400, wanted = 40;
  const double sigma = 20.5;
  Eigen::VectorXd shifted_theta;
  DenseOperator op = shift_invert_like(n, shifted_theta);  // theta_i = 1 / (lambda_i - 0)
  Eigen::VectorXd lambda = shifted_theta.cwiseInverse();   // ascending
  // M = B^1/2 Q diag(theta) Q^T B^1/2: the same eigenvectors with theta_i = 1 / (lambda_i - sigma).
  const Eigen::VectorXd root = op.b.cwiseSqrt();
  const Eigen::MatrixXd K = root.cwiseInverse().asDiagonal() * op.M * root.cwiseInverse().asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (K + K.transpose()));
  const Eigen::VectorXd theta = (eig.eigenvalues().cwiseInverse().array() - sigma).inverse().matrix();
  op.M = root.asDiagonal() * eig.eigenvectors() * theta.asDiagonal() * eig.eigenvectors().transpose() * root.asDiagonal();
  op.M = 0.5 * (op.M + op.M.transpose());
  std::sort(lambda.data(), lambda.data() + n);
  LanczosOptions options;
  options.wanted = wanted;
  options.by_inverse = true;
  const LanczosResult result = lanczos_largest(op.apply(), op.b, options);
  REQUIRE(result.converged);
  REQUIRE(result.values.size() == wanted);
  CHECK(result.values.minCoeff() < 0.0);  // both sides of sigma
  CHECK(result.values.maxCoeff() > 0.0);
  for (Eigen::Index i = 0; i < wanted; ++i) CHECK(std::abs(sigma + 1.0 / result.values[i] - lambda[i]) < 1e-9 * lambda[i]);
  // Ranked by theta instead, the wanted pairs are those nearest above sigma: others.
  options.by_inverse = false;
  const LanczosResult by_theta = lanczos_largest(op.apply(), op.b, options);
  REQUIRE(by_theta.converged);
  CHECK(by_theta.values.minCoeff() > 0.0);
}

TEST_CASE("Lanczos reports no convergence on an invariant subspace or too few steps") {
  // Three distinct eigenvalues: the Krylov space is three-dimensional, so five pairs never converge.
  const Eigen::Index n = 60;
  DenseOperator op;
  op.b = Eigen::VectorXd::Ones(n);
  op.M = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) op.M(i, i) = 1.0 + static_cast<double>(i % 3);
  LanczosOptions options;
  options.wanted = 5;
  const LanczosResult invariant = lanczos_largest(op.apply(), op.b, options);
  CHECK_FALSE(invariant.converged);
  CHECK(invariant.values.size() == 0);
  CHECK(invariant.steps <= 4);
  // A spectrum that needs more steps than allowed.
  Eigen::VectorXd theta;
  const DenseOperator slow = shift_invert_like(300, theta);
  options.wanted = 40;
  options.max_steps = 45;
  CHECK_FALSE(lanczos_largest(slow.apply(), slow.b, options).converged);
  // Nothing to do for more wanted than the dimension allows.
  options.wanted = 300;
  options.max_steps = 0;
  CHECK_FALSE(lanczos_largest(slow.apply(), slow.b, options).converged);
}

TEST_CASE("selective reorthogonalisation touches fewer vectors for the same eigenpairs") {
  const Eigen::Index n = 600, wanted = 60;
  Eigen::VectorXd theta;
  const DenseOperator op = shift_invert_like(n, theta);
  LanczosOptions options;
  options.wanted = wanted;
  options.selective = false;
  const LanczosResult all = lanczos_largest(op.apply(), op.b, options);
  options.selective = true;
  const LanczosResult selective = lanczos_largest(op.apply(), op.b, options);
  REQUIRE(all.converged);
  REQUIRE(selective.converged);
  CHECK(selective.reorthogonalized_columns < all.reorthogonalized_columns);
  CHECK(selective.reorthogonalized_columns > 0);
  for (Eigen::Index i = 0; i < wanted; ++i) CHECK(std::abs(selective.values[i] - all.values[i]) < 1e-10 * theta[0]);
  // The same eigenvectors up to sign.
  const Eigen::MatrixXd overlap = all.vectors.transpose() * op.b.asDiagonal() * selective.vectors;
  for (Eigen::Index i = 0; i < wanted; ++i) CHECK(std::abs(std::abs(overlap(i, i)) - 1.0) < 1e-8);
}
