// The generalised eigen solver: Spectra's and seqsim's Lanczos in shift-invert mode against a
// dense solve, B-orthonormality, factorisations, the KLBO with K = I against the LBO.

#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <cmath>

#include "seqsim/core/error.hpp"
#include "seqsim/geometry/curvature.hpp"
#include "seqsim/geometry/eigen_solver.hpp"
#include "seqsim/geometry/laplacian.hpp"
#include "seqsim/geometry/primitives.hpp"

using namespace seqsim;

namespace {

/// An ellipsoid with distinct axes: a spectrum without symmetry multiplicities.
TriangleSoup ellipsoid(int subdivisions) {
  TriangleSoup mesh = icosphere(subdivisions, 1.0);
  mesh.V.col(1) *= 0.75;
  mesh.V.col(2) *= 0.55;
  return mesh;
}

/// The mass matrix of \p op times a density between 0.1 and 0.9 that varies from vertex to
/// vertex: a non-uniform inner product like the kinetic operator's.
Eigen::VectorXd varying_inner_product(const CotanLaplacian& op) {
  Eigen::VectorXd density(op.mass.size());
  for (Eigen::Index v = 0; v < density.size(); ++v) density[v] = 0.5 + 0.4 * std::sin(3.0 * v);
  return op.mass.cwiseProduct(density);
}

/// max_j || W phi_j - lambda_j B phi_j || / (lambda_j + 1), the residual of each eigenpair.
double residual(const Eigen::SparseMatrix<double>& W, const Eigen::VectorXd& B, const Eigenpairs& pairs) {
  double worst = 0.0;
  for (Eigen::Index j = 0; j < pairs.values.size(); ++j) {
    const Eigen::VectorXd r = W * pairs.vectors.col(j) - pairs.values[j] * B.cwiseProduct(pairs.vectors.col(j));
    worst = std::max(worst, r.norm() / (pairs.values[j] + 1.0));
  }
  return worst;
}

/// max_j || W phi_j - lambda_j B phi_j ||_{B^-1} / lambda_k: the residual in the norm in which an
/// exact pair's B phi has norm 1, relative to the largest eigenvalue asked for (scale-free, and
/// not dominated by the pairs near lambda = 0 as the residual above is).
double relative_residual(const Eigen::SparseMatrix<double>& W, const Eigen::VectorXd& B, const Eigenpairs& pairs) {
  double worst = 0.0;
  for (Eigen::Index j = 0; j < pairs.values.size(); ++j) {
    const Eigen::VectorXd r = W * pairs.vectors.col(j) - pairs.values[j] * B.cwiseProduct(pairs.vectors.col(j));
    worst = std::max(worst, std::sqrt(r.cwiseAbs2().dot(B.cwiseInverse())));
  }
  return worst / pairs.values[pairs.values.size() - 1];
}

}  // namespace

TEST_CASE("Spectra shift-invert agrees with a dense solve on a small mesh") {
  const CotanLaplacian op = cotan_laplacian(ellipsoid(2));  // 162 vertices
  // A positive, non-constant B: the general generalised problem, not only the LBO.
  const Eigen::VectorXd B = varying_inner_product(op);
  EigenSolveOptions sparse, dense;
  sparse.eigenpairs = dense.eigenpairs = 20;
  sparse.method = EigenMethod::Sparse;
  sparse.factorization = Factorization::Eigen;
  dense.method = EigenMethod::Dense;
  const Eigenpairs a = smallest_eigenpairs(op.W, B, sparse);
  const Eigenpairs b = smallest_eigenpairs(op.W, B, dense);
  CHECK(a.report.method == "spectra-shift-invert");
  CHECK(b.report.method == "dense");
  REQUIRE(a.values.size() == 20);
  for (Eigen::Index j = 1; j < 20; ++j) CHECK(a.values[j] >= a.values[j - 1]);  // ascending
  CHECK(std::abs(a.values[0]) < 1e-9);
  CHECK((a.values - b.values).cwiseAbs().maxCoeff() < 1e-8 * b.values.maxCoeff());
  // B-orthonormal, and each eigenvector equal to the dense one up to sign (simple spectrum).
  const Eigen::MatrixXd gram = a.vectors.transpose() * B.asDiagonal() * a.vectors;
  CHECK((gram - Eigen::MatrixXd::Identity(20, 20)).cwiseAbs().maxCoeff() < 1e-9);
  for (Eigen::Index j = 0; j < 20; ++j) {
    const double overlap = std::abs(a.vectors.col(j).dot(B.cwiseProduct(b.vectors.col(j))));
    CHECK(overlap == Approx(1.0).epsilon(1e-7));
  }
  CHECK(residual(op.W, B, a) < 1e-8);
  CHECK(residual(op.W, B, b) < 1e-8);
}

TEST_CASE("seqsim's Lanczos agrees with a dense solve and with Spectra on a mesh") {
  const CotanLaplacian op = cotan_laplacian(ellipsoid(3));  // 642 vertices
  const Eigen::VectorXd B = varying_inner_product(op);
  EigenSolveOptions lanczos, spectra, dense;
  lanczos.eigenpairs = spectra.eigenpairs = dense.eigenpairs = 60;
  lanczos.method = EigenMethod::Lanczos;
  lanczos.lanczos_shift = 0.0;  // from below the spectrum; from inside it: the next test
  spectra.method = EigenMethod::Sparse;
  dense.method = EigenMethod::Dense;
  const Eigenpairs a = smallest_eigenpairs(op.W, B, lanczos);
  const Eigenpairs s = smallest_eigenpairs(op.W, B, spectra);
  const Eigenpairs d = smallest_eigenpairs(op.W, B, dense);
  CHECK(a.report.method == "lanczos-shift-invert");
  CHECK(a.report.reorthogonalizations > 0);
  CHECK(a.report.reorthogonalizations < a.report.operations);
  REQUIRE(a.values.size() == 60);
  for (Eigen::Index j = 1; j < 60; ++j) CHECK(a.values[j] >= a.values[j - 1]);
  CHECK((a.values - d.values).cwiseAbs().maxCoeff() < 1e-8 * d.values.maxCoeff());
  CHECK((a.values - s.values).cwiseAbs().maxCoeff() < 1e-9 * s.values.maxCoeff());
  const Eigen::MatrixXd gram = a.vectors.transpose() * B.asDiagonal() * a.vectors;
  CHECK((gram - Eigen::MatrixXd::Identity(60, 60)).cwiseAbs().maxCoeff() < 1e-8);
  for (Eigen::Index j = 0; j < 60; ++j) {
    const double overlap = std::abs(a.vectors.col(j).dot(B.cwiseProduct(d.vectors.col(j))));
    CHECK(overlap == Approx(1.0).epsilon(1e-7));
  }
  CHECK(residual(op.W, B, a) < 1e-8);
}

TEST_CASE("seqsim's Lanczos from inside the wanted spectrum gives the pairs it gives from below, in fewer steps") {
  const CotanLaplacian op = cotan_laplacian(ellipsoid(4));  // 2,562 vertices
  const Eigen::VectorXd B = varying_inner_product(op);
  EigenSolveOptions below;
  below.eigenpairs = 100;
  below.method = EigenMethod::Lanczos;
  below.lanczos_shift = 0.0;
  const Eigenpairs b = smallest_eigenpairs(op.W, B, below);
  REQUIRE(b.report.method == "lanczos-shift-invert");
  CHECK(b.report.shift < 0.0);
  CHECK(relative_residual(op.W, B, b) < 1e-9);
  // The default (half of Weyl's estimate of the k-th eigenvalue), a shift half as high, and one
  // above the k-th eigenvalue, from which it converges too slowly and starts again from below.
  for (const double fraction : {0.5, 0.25, 3.0}) {
    INFO("lanczos_shift " << fraction);
    EigenSolveOptions inside = below;
    inside.lanczos_shift = fraction;
    const Eigenpairs a = smallest_eigenpairs(op.W, B, inside);
    if (fraction < 1.0) {
      CHECK(a.report.method == "lanczos-shift-invert");
      CHECK(a.report.shift > 0.0);
    }
    CHECK(a.report.inertia_checked);
    REQUIRE(a.values.size() == 100);
    for (Eigen::Index j = 1; j < 100; ++j) CHECK(a.values[j] >= a.values[j - 1]);
    CHECK((a.values - b.values).cwiseAbs().maxCoeff() < 1e-9 * b.values.maxCoeff());
    double worst_overlap = 1.0;
    for (Eigen::Index j = 0; j < 100; ++j)
      worst_overlap = std::min(worst_overlap, std::abs(a.vectors.col(j).dot(B.cwiseProduct(b.vectors.col(j)))));
    CHECK(worst_overlap == Approx(1.0).epsilon(1e-7));
    // Less accurate than from below (3.5e-11 here): the indefinite factor's solves carry a larger
    // backward error. Measured 9e-10 at 0.5 and 6e-8 at 0.25 on this mesh.
    CHECK(relative_residual(op.W, B, a) < 2e-7);
    if (fraction == 0.5) CHECK(a.report.operations < b.report.operations);
  }
  EigenSolveOptions bad = below;
  bad.lanczos_shift = -1.0;
  CHECK_THROWS_AS(smallest_eigenpairs(op.W, B, bad), NumericalError);
}

TEST_CASE("seqsim's Lanczos returns a sphere's repeated eigenvalues in full") {
  // Bands of 1, 3, 5, 7, 9, 11 equal eigenvalues (up to discretisation): single-vector Lanczos
  // finds the copies only through rounding, and the inertia check (or Spectra) must make up for it.
  const CotanLaplacian op = cotan_laplacian(icosphere(3, 1.0));
  EigenSolveOptions lanczos, dense;
  lanczos.eigenpairs = dense.eigenpairs = 36;
  lanczos.method = EigenMethod::Lanczos;
  dense.method = EigenMethod::Dense;
  const Eigenpairs d = smallest_eigenpairs(op.W, op.mass, dense);
  // From inside the spectrum (the default) the Lanczos finds every copy on this mesh.
  const Eigenpairs inside = smallest_eigenpairs(op.W, op.mass, lanczos);
  CHECK((inside.values - d.values).cwiseAbs().maxCoeff() < 1e-8 * d.values.maxCoeff());
  CHECK(relative_residual(op.W, op.mass, inside) < 2e-7);
  // From below it, it misses one: the fallback's test.
  lanczos.lanczos_shift = 0.0;
  const Eigenpairs a = smallest_eigenpairs(op.W, op.mass, lanczos);
  CHECK((a.values - d.values).cwiseAbs().maxCoeff() < 1e-8 * d.values.maxCoeff());
  const Eigen::MatrixXd gram = a.vectors.transpose() * op.mass.asDiagonal() * a.vectors;
  CHECK((gram - Eigen::MatrixXd::Identity(36, 36)).cwiseAbs().maxCoeff() < 1e-8);
  CHECK(residual(op.W, op.mass, a) < 1e-8);
  // Here seqsim's Lanczos ran and missed a copy, which the inertia check found: the pairs are
  // Spectra's. (Should the Lanczos one day find every copy, this mesh no longer tests the fallback.)
  CHECK(a.report.reorthogonalizations > 0);
  CHECK(a.report.inertia_checked);
  CHECK(a.report.method == "spectra-shift-invert");
}

TEST_CASE("Eigen and CHOLMOD factorisations give the same eigenpairs") {
  if (!have_cholmod()) {
    const CotanLaplacian op = cotan_laplacian(ellipsoid(2));
    EigenSolveOptions options;
    options.method = EigenMethod::Sparse;
    options.factorization = Factorization::Cholmod;
    CHECK_THROWS_WITH(smallest_eigenpairs(op.W, op.mass, options), Catch::Matchers::Contains("without CHOLMOD"));
    return;
  }
  const CotanLaplacian op = cotan_laplacian(ellipsoid(3));  // 642 vertices
  EigenSolveOptions eigen, cholmod;
  eigen.eigenpairs = cholmod.eigenpairs = 30;
  eigen.method = cholmod.method = EigenMethod::Sparse;
  eigen.factorization = Factorization::Eigen;
  cholmod.factorization = Factorization::Cholmod;
  const Eigenpairs a = smallest_eigenpairs(op.W, op.mass, eigen);
  const Eigenpairs b = smallest_eigenpairs(op.W, op.mass, cholmod);
  CHECK(a.report.factorization == "eigen-ldlt");
  CHECK(b.report.factorization == "cholmod-llt");
  CHECK((a.values - b.values).cwiseAbs().maxCoeff() < 1e-9 * a.values.maxCoeff());
}

TEST_CASE("the KLBO with K = I is the LBO, and a sphere's kinetic density is 1") {
  const TriangleSoup mesh = ellipsoid(3);
  const CotanLaplacian op = cotan_laplacian(mesh);
  EigenSolveOptions options;
  options.eigenpairs = 25;
  const OperatorEigenbasis lbo = operator_eigenbasis(op, Eigen::VectorXd(), options);
  const OperatorEigenbasis klbo = operator_eigenbasis(op, Eigen::VectorXd::Ones(op.mass.size()), options);
  CHECK((lbo.values - klbo.values).cwiseAbs().maxCoeff() < 1e-10 * lbo.values.maxCoeff());
  CHECK((lbo.B - klbo.B).cwiseAbs().maxCoeff() == 0.0);
  CHECK(lbo.zero_modes == 1);
  // On a round sphere H = 1/R and s = sqrt(area / 4 pi) = R, so K = s H = 1 up to discretisation.
  const TriangleSoup sphere = icosphere(4, 3.0);
  const Eigen::VectorXd density =
      kinetic_density(principal_curvatures(sphere).mean, face_areas(sphere).sum(), 1e-8);
  CHECK((density.array() - 1.0).abs().maxCoeff() < 0.01);
  // Concave vertices get epsilon.
  Eigen::VectorXd h(3);
  h << -1.0, 0.0, 2.0;
  const Eigen::VectorXd k = kinetic_density(h, 4.0 * M_PI, 1e-8);
  CHECK(k[0] == 1e-8);
  CHECK(k[1] == 1e-8);
  CHECK(k[2] == Approx(2.0));
}

TEST_CASE("the KLBO eigenproblem stays solvable with near-zero density on concave regions") {
  // A fat torus (R < 2a): near the inner equator H < 0, so K = epsilon there (B nearly singular).
  const TriangleSoup mesh = torus(1.0, 0.7, 64, 32);
  const CotanLaplacian op = cotan_laplacian(mesh);
  const Eigen::VectorXd density = kinetic_density(principal_curvatures(mesh).mean, op.mass.sum(), 1e-8);
  CHECK((density.array() == 1e-8).count() > 100);
  for (const EigenMethod method : {EigenMethod::Automatic, EigenMethod::Lanczos}) {
    EigenSolveOptions options;
    options.eigenpairs = 30;
    options.method = method;
    const OperatorEigenbasis basis = operator_eigenbasis(op, density, options);
    CHECK(basis.values.allFinite());
    CHECK(std::abs(basis.values[0]) < 1e-8 * basis.values[29]);
    CHECK(basis.values[1] > 0.0);
    const Eigen::MatrixXd gram = basis.vectors.transpose() * basis.B.asDiagonal() * basis.vectors;
    // Orthonormal to rounding, although the inner product has entries of 1e-8 relative (seqsim's
    // Lanczos: its Ritz vectors alone are orthonormal to about sqrt(eps) only, 2.5e-8 here in a
    // sanitizer build; the Cholesky QR step at its end gives the rest).
    CHECK((gram - Eigen::MatrixXd::Identity(30, 30)).cwiseAbs().maxCoeff() < 1e-13);
  }
}

TEST_CASE("the eigen solver rejects a bad inner product") {
  const CotanLaplacian op = cotan_laplacian(icosphere(1));
  Eigen::VectorXd B = op.mass;
  B[3] = 0.0;
  CHECK_THROWS_WITH(smallest_eigenpairs(op.W, B), Catch::Matchers::Contains("positive"));
  CHECK_THROWS_AS(smallest_eigenpairs(op.W, op.mass.head(5)), NumericalError);
}

TEST_CASE("seqsim's Lanczos with selective reorthogonalisation converges on 100 pairs of a larger mesh") {
  // Where the loss of orthogonality is spread over the basis, as on captured frames: a
  // reorthogonalisation that leaves out vectors which still need it (between the runs it found
  // and the vector just made) no longer converges in 3 k + 16 steps and would fall back to Spectra.
  const CotanLaplacian op = cotan_laplacian(ellipsoid(4));  // 2,562 vertices
  const Eigen::VectorXd B = varying_inner_product(op);
  EigenSolveOptions lanczos, spectra;
  lanczos.eigenpairs = spectra.eigenpairs = 100;
  lanczos.method = EigenMethod::Lanczos;
  spectra.method = EigenMethod::Sparse;
  const Eigenpairs a = smallest_eigenpairs(op.W, B, lanczos);
  const Eigenpairs s = smallest_eigenpairs(op.W, B, spectra);
  CHECK(a.report.method == "lanczos-shift-invert");
  CHECK(a.report.operations < 3 * 100 + 16);
  CHECK((a.values - s.values).cwiseAbs().maxCoeff() < 1e-9 * s.values.maxCoeff());
  CHECK(residual(op.W, B, a) < 1e-8);
}
