#include "seqsim/geometry/eigen_solver.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Spectra/SymGEigsShiftSolver.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>
#ifdef SEQSIM_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

#include "seqsim/core/error.hpp"
#include "seqsim/geometry/lanczos.hpp"

namespace seqsim {
namespace {

using Clock = std::chrono::steady_clock;
using SparseMatrix = Eigen::SparseMatrix<double>;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

using LDLT = Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>>;

/// The negative pivots of an LDL^T of W - tau B: by Sylvester's law of inertia, the number of
/// eigenvalues of W phi = lambda B phi below tau; -1 when the factorisation broke down.
Eigen::Index negative_pivots(const LDLT& factor) {
  if (factor.info() != Eigen::Success || !factor.vectorD().allFinite()) return -1;
  return (factor.vectorD().array() < 0.0).count();
}

/// The solves of an LDL^T factorisation from a copy of its factor in plain arrays: P^T L D L^T P,
/// L unit lower triangular in compressed columns without its diagonal, as SimplicialLDLT keeps it.
class LdltSolve {
 public:
  LdltSolve() = default;
  explicit LdltSolve(const LDLT& factor) : n_(factor.rows()) {
    const SparseMatrix& L = factor.matrixL().nestedExpression();
    outer_.assign(static_cast<std::size_t>(n_) + 1, 0);
    rows_.reserve(static_cast<std::size_t>(L.nonZeros()));
    values_.reserve(static_cast<std::size_t>(L.nonZeros()));
    for (Eigen::Index j = 0; j < n_; ++j) {
      for (SparseMatrix::InnerIterator it(L, j); it; ++it)
        if (it.index() > j) rows_.push_back(static_cast<int>(it.index())), values_.push_back(it.value());
      outer_[static_cast<std::size_t>(j) + 1] = static_cast<int>(rows_.size());
    }
    inverse_pivots_ = factor.vectorD().cwiseInverse();
    for (const double value : values_) largest_multiplier_ = std::max(largest_multiplier_, std::abs(value));
    permutation_ = factor.permutationP().indices();
    inverse_permutation_ = factor.permutationPinv().indices();
    z_.resize(n_);
  }

  /// x = (W - sigma B)^-1 b. With \p split_sums false these are LDLT::solve's operations in its
  /// order (the same bits: the permutation, the forward substitution by columns, the pivots'
  /// reciprocals, the backward substitution summing each row in order). With true, each row of
  /// the backward substitution is summed in four partial sums, which breaks its chain of
  /// dependent multiply-adds (1.4x faster on a 10k-vertex Laplacian; the result within a few
  /// ulps of the other). Not reentrant (one scratch vector): one caller at a time.
  void solve(const double* b, double* x, bool split_sums) const {
    double* z = z_.data();
    const int* outer = outer_.data();
    const int* rows = rows_.data();
    const double* values = values_.data();
    for (Eigen::Index i = 0; i < n_; ++i) z[permutation_[i]] = b[i];
    for (Eigen::Index j = 0; j < n_; ++j) {
      const double t = z[j];
      if (t != 0.0)
        for (int k = outer[j]; k < outer[j + 1]; ++k) z[rows[k]] -= t * values[k];
    }
    for (Eigen::Index j = 0; j < n_; ++j) z[j] = inverse_pivots_[j] * z[j];
    for (Eigen::Index j = n_ - 1; j >= 0; --j) {
      int k = outer[j];
      const int end = outer[j + 1];
      if (!split_sums) {
        double t = z[j];
        for (; k < end; ++k) t -= values[k] * z[rows[k]];
        z[j] = t;
        continue;
      }
      double partial[4] = {0.0, 0.0, 0.0, 0.0};
      for (; k + 4 <= end; k += 4)
        for (int q = 0; q < 4; ++q) partial[q] += values[k + q] * z[rows[k + q]];
      double sum = (partial[0] + partial[1]) + (partial[2] + partial[3]);
      for (; k < end; ++k) sum += values[k] * z[rows[k]];
      z[j] -= sum;
    }
    for (Eigen::Index i = 0; i < n_; ++i) x[inverse_permutation_[i]] = z[i];
  }

  /// max |L_ij|: without pivoting, an LDL^T of an indefinite matrix is stable while it stays
  /// small (the backward error grows with |L| |D| |L^T|).
  double largest_multiplier() const { return largest_multiplier_; }

 private:
  Eigen::Index n_ = 0;
  double largest_multiplier_ = 0.0;
  std::vector<int> outer_, rows_;
  std::vector<double> values_;
  Eigen::VectorXd inverse_pivots_;
  Eigen::VectorXi permutation_, inverse_permutation_;
  mutable Eigen::VectorXd z_;
};

/// y = (W - sigma B)^-1 x through a sparse Cholesky factorisation (Spectra's OpType interface).
template <class Solver>
class ShiftInvertOperator {
 public:
  using Scalar = double;
  ShiftInvertOperator(const SparseMatrix& W, const Eigen::VectorXd& B, EigenSolveReport& report)
      : W_(W), B_(B), report_(report) {}

  Eigen::Index rows() const { return W_.rows(); }
  Eigen::Index cols() const { return W_.cols(); }

  void set_shift(double sigma) {
    if (factored_ && sigma == sigma_) return;
    const auto start = Clock::now();
    if (analyzed_)
      solver_.factorize(shifted(sigma));  // the same pattern: the ordering made before
    else
      solver_.compute(shifted(sigma));
    analyzed_ = true;
    if (solver_.info() != Eigen::Success)
      throw NumericalError("eigen solve: the Cholesky factorisation of W - sigma B failed (W not positive "
                           "semidefinite, or non-finite entries)");
    if constexpr (std::is_same_v<Solver, LDLT>) solve_ = LdltSolve(solver_);
    sigma_ = sigma;
    factored_ = true;
    report_.factor_seconds += seconds_since(start);
  }

  /// The number of eigenvalues below \p tau (negative_pivots), from an LDL^T of W - tau B that
  /// reuses this operator's ordering when its solver is an LDL^T (the solves keep the
  /// factorisation at sigma: solve_ is a copy of it); -1 when the factorisation breaks down.
  Eigen::Index count_below(double tau) {
    if constexpr (std::is_same_v<Solver, LDLT>) {
      if (analyzed_) {
        solver_.factorize(shifted(tau));
        return negative_pivots(solver_);
      }
    }
    return negative_pivots(LDLT(shifted(tau)));
  }

  /// max |L_ij| of the factorisation the solves use (0 for CHOLMOD's LLT, which is only used
  /// positive definite: no shift inside the spectrum is tried over it).
  double largest_multiplier() const {
    if constexpr (std::is_same_v<Solver, LDLT>) return solve_.largest_multiplier();
    return 0.0;
  }

  /// y = (W - sigma B)^-1 x, LDLT::solve's operations (Spectra's interface).
  void perform_op(const double* x_in, double* y_out) const { apply(x_in, y_out, false); }
  /// The same with the backward substitution's sums split (LdltSolve::solve): faster, not the
  /// same bits. For seqsim's Lanczos.
  void perform_op_split(const double* x_in, double* y_out) const { apply(x_in, y_out, true); }

 private:
  void apply(const double* x_in, double* y_out, bool split_sums) const {
    ++report_.operations;
    if constexpr (std::is_same_v<Solver, LDLT>) {
      solve_.solve(x_in, y_out, split_sums);
    } else {
      Eigen::Map<const Eigen::VectorXd> x(x_in, W_.rows());
      Eigen::Map<Eigen::VectorXd> y(y_out, W_.rows());
      y = solver_.solve(x);
    }
  }

  const SparseMatrix& W_;
  const Eigen::VectorXd& B_;
  EigenSolveReport& report_;
  SparseMatrix shifted(double sigma) const {
    SparseMatrix diagonal(W_.rows(), W_.cols());
    diagonal.setIdentity();
    diagonal.diagonal() = B_;
    return W_ - sigma * diagonal;
  }

  Solver solver_;
  LdltSolve solve_;  // the factorisation at sigma_ (LDLT only; solver_ may hold another since)
  double sigma_ = 0.0;
  bool analyzed_ = false;  // the ordering and symbolic factorisation exist
  bool factored_ = false;  // the solves use the factorisation at sigma_
};

/// y = B x for the diagonal B (Spectra's BOpType interface).
class DiagonalOperator {
 public:
  using Scalar = double;
  explicit DiagonalOperator(const Eigen::VectorXd& B) : B_(B) {}
  Eigen::Index rows() const { return B_.size(); }
  Eigen::Index cols() const { return B_.size(); }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, B_.size());
    Eigen::Map<Eigen::VectorXd> y(y_out, B_.size());
    y = B_.cwiseProduct(x);
  }

 private:
  const Eigen::VectorXd& B_;
};

void sort_ascending(Eigenpairs& pairs) {
  std::vector<Eigen::Index> order(static_cast<std::size_t>(pairs.values.size()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return pairs.values[a] < pairs.values[b]; });
  Eigen::VectorXd values(pairs.values.size());
  Eigen::MatrixXd vectors(pairs.vectors.rows(), pairs.vectors.cols());
  for (std::size_t i = 0; i < order.size(); ++i) {
    values[static_cast<Eigen::Index>(i)] = pairs.values[order[i]];
    vectors.col(static_cast<Eigen::Index>(i)) = pairs.vectors.col(order[i]);
  }
  pairs.values = std::move(values);
  pairs.vectors = std::move(vectors);
}

/// Dense shift-invert: the eigenpairs of B^1/2 (W - sigma B)^-1 B^1/2. Exact like any dense solve,
/// and, unlike the eigenvalues of B^-1/2 W B^-1/2, accurate at the low end of the spectrum when B
/// spans many orders of magnitude (the KLBO's epsilon, mass floors).
Eigenpairs dense_solve(const SparseMatrix& W, const Eigen::VectorXd& B, Eigen::Index k, double shift) {
  Eigen::MatrixXd M = Eigen::MatrixXd(W);
  M.diagonal() -= shift * B;
  const Eigen::LLT<Eigen::MatrixXd> factor(M);
  if (factor.info() != Eigen::Success)
    throw NumericalError("eigen solve: the Cholesky factorisation of W - sigma B failed (W not positive semidefinite)");
  const Eigen::VectorXd root = B.cwiseSqrt();
  Eigen::MatrixXd G = factor.solve(Eigen::MatrixXd(root.asDiagonal()));
  G = root.asDiagonal() * G;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (G + G.transpose()));
  if (eig.info() != Eigen::Success) throw NumericalError("eigen solve: the dense symmetric solver failed");
  // nu = 1 / (lambda - sigma), largest first for the smallest lambda.
  const Eigen::Index n = W.rows();
  Eigenpairs pairs;
  pairs.values.resize(k);
  pairs.vectors.resize(n, k);
  for (Eigen::Index j = 0; j < k; ++j) {
    pairs.values[j] = shift + 1.0 / eig.eigenvalues()[n - 1 - j];
    pairs.vectors.col(j) = eig.eigenvectors().col(n - 1 - j).cwiseQuotient(root);
  }
  pairs.report.method = "dense";
  pairs.report.shift = shift;
  return pairs;
}

/// Spectra on nev eigenpairs (nev > k, see below).
template <class Solver>
Eigenpairs spectra_solve(ShiftInvertOperator<Solver>& op, DiagonalOperator& b_op, Eigen::Index n, Eigen::Index nev,
                         const EigenSolveOptions& options, EigenSolveReport& report) {
  Eigen::Index subspace = options.subspace > 0 ? options.subspace : std::max<Eigen::Index>(2 * nev + 1, nev + 32);
  subspace = std::min(std::max(subspace, nev + 1), n);
  for (int attempt = 0; attempt < 2; ++attempt) {
    Spectra::SymGEigsShiftSolver<ShiftInvertOperator<Solver>, DiagonalOperator, Spectra::GEigsMode::ShiftInvert> eigs(
        op, b_op, nev, subspace, report.shift);
    eigs.init();
    eigs.compute(Spectra::SortRule::LargestMagn, options.max_iterations, options.tolerance);
    report.iterations += static_cast<int>(eigs.num_iterations());
    report.subspace = static_cast<int>(subspace);
    if (eigs.info() == Spectra::CompInfo::Successful) {
      Eigenpairs pairs;
      pairs.values = eigs.eigenvalues();
      pairs.vectors = eigs.eigenvectors();
      sort_ascending(pairs);
      return pairs;
    }
    if (subspace == n) break;
    subspace = std::min(2 * subspace, n);
  }
  throw NumericalError("eigen solve: Lanczos did not converge to " + std::to_string(nev) + " eigenpairs in " +
                       std::to_string(options.max_iterations) + " restarts (subspace " + std::to_string(subspace) +
                       ", n = " + std::to_string(n) + ")");
}

/// Largest max |L_ij| accepted from an LDL^T of W - sigma B with sigma inside the spectrum: on
/// the shared captures' frames the solves' componentwise backward error stayed below 1e-12 up to
/// it, and reached 4e-11 beyond (docs/descriptors-spectral.md).
constexpr double max_inside_multiplier = 1e3;

/// A shift inside the wanted spectrum, \p fraction of Weyl's estimate 4 pi k / sum(B) of the k-th
/// eigenvalue, or 0.9 or 0.8 times it where the LDL^T there breaks down or grows beyond
/// max_inside_multiplier (one operator in ten at 0.5 on the shared captures' frames, none at all
/// three); \p op is left factorised at it. Nothing when all three fail. (Lower, not higher: the
/// higher sigma, the closer together the lowest eigenvalues lie in theta, and the less accurate
/// their vectors.)
template <class Solver>
std::optional<double> inside_shift(ShiftInvertOperator<Solver>& op, const Eigen::VectorXd& B, Eigen::Index k,
                                   double fraction) {
  const double weyl = 4.0 * M_PI * static_cast<double>(k) / B.sum();
  for (const double factor : {1.0, 0.9, 0.8}) {
    const double shift = factor * fraction * weyl;
    try {
      op.set_shift(shift);
    } catch (const NumericalError&) {
      continue;  // a zero pivot
    }
    if (op.largest_multiplier() <= max_inside_multiplier) return shift;
  }
  return std::nullopt;
}

/// Rayleigh-Ritz for W phi = lambda B phi in the span of those of \p pairs' vectors whose
/// eigenvalue is below \p limit. From a shift sigma inside the spectrum the eigenvalues far below
/// it lie close together in theta = 1 / (lambda - sigma), and their Ritz vectors come out mixed
/// with each other at about 1e-8 (the constant mode of a crane frame off constant by 9e-9); the
/// projected problem separates them again (1e-11). The vectors are B-orthonormal
/// (lanczos_largest's last step), so the projected problem is a standard one. (Over all k pairs
/// it cost more, 1.27x faster solves than from below on captured frames instead of 1.38x, and
/// the tests saw no difference.)
void rayleigh_ritz_below(const SparseMatrix& W, Eigenpairs& pairs, double limit) {
  const Eigen::Index m = (pairs.values.array() < limit).count();  // values ascending
  if (m < 2) return;
  const auto X = pairs.vectors.leftCols(m);
  const Eigen::MatrixXd WX = W * X;
  Eigen::MatrixXd G = X.transpose() * WX;
  G = 0.5 * (G + G.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> projected(G);
  if (projected.info() != Eigen::Success) return;  // keep the Ritz pairs as they are
  pairs.values.head(m) = projected.eigenvalues();
  pairs.vectors.leftCols(m) = Eigen::MatrixXd(X * projected.eigenvectors());
}

/// seqsim's Lanczos (lanczos.hpp) on the \p wanted smallest pairs at \p shift (below the
/// spectrum, or inside it from inside_shift); nothing when it does not converge.
template <class Solver>
std::optional<Eigenpairs> lanczos_solve(ShiftInvertOperator<Solver>& op, const SparseMatrix& W, const Eigen::VectorXd& B,
                                        Eigen::Index wanted, double shift, const EigenSolveOptions& options,
                                        EigenSolveReport& report) {
  const bool inside = shift > 0.0;
  op.set_shift(shift);
  Eigen::VectorXd scaled(B.size());
  const LinearOperator apply = [&](const double* x, double* y) {
    scaled = B.cwiseProduct(Eigen::Map<const Eigen::VectorXd>(x, B.size()));
    op.perform_op_split(scaled.data(), y);
  };
  LanczosOptions lanczos;
  lanczos.wanted = wanted;
  lanczos.tolerance = options.tolerance;
  if (inside) {
    // theta = 1 / (lambda - sigma) on both sides of 0; ranked by -1/theta, the smallest lambda
    // first. Converging in about 1.6 to 1.8 wanted steps on captured frames, so tested from 1.25
    // wanted on, every 5, and given up after 2 wanted + 16 (a few in a hundred solves, which then
    // start again from below the spectrum).
    lanczos.by_inverse = true;
    lanczos.first_check = wanted + wanted / 4 + 1;
    lanczos.check_interval = 5;
    lanczos.max_steps = 2 * wanted + 16;
  }
  LanczosResult result = lanczos_largest(apply, B, lanczos);
  report.reorthogonalizations += result.reorthogonalizations;
  // From below the spectrum theta = 1 / (lambda - sigma) > 0, as W - sigma B is positive
  // definite; largest first is lambda ascending.
  if (!result.converged || (!inside && !(result.values.minCoeff() > 0.0))) return std::nullopt;
  Eigenpairs pairs;
  pairs.values = (shift + result.values.array().inverse()).matrix();
  pairs.vectors = std::move(result.vectors);
  // Those below sigma (limited to those below half of it, the heat kernel's large-time limit and
  // the spectral invariance tests still saw the mixing).
  if (inside) rayleigh_ritz_below(W, pairs, shift);
  report.shift = shift;
  return pairs;
}

/// Single-vector Lanczos can converge to the wanted number of Ritz values while a copy of an
/// exactly repeated eigenvalue (a symmetric mesh: a sphere's bands) is still missing, and return
/// a later eigenvalue in its place. So more pairs than asked are computed, and the count below
/// the k-th is checked by Sylvester's law of inertia; on a miss, the margin grows.
template <class Solver>
Eigenpairs sparse_solve(const SparseMatrix& W, const Eigen::VectorXd& B, Eigen::Index k, const EigenSolveOptions& options,
                        const char* factorization) {
  const Eigen::Index n = W.rows();
  EigenSolveReport report;
  report.factorization = factorization;
  const double below_spectrum = -options.relative_shift / B.sum();
  report.shift = below_spectrum;
  ShiftInvertOperator<Solver> op(W, B, report);
  DiagonalOperator b_op(B);
  // tau just above the k-th eigenvalue; exactly the eigenvalues below it must have been found. When
  // they were, \p pairs is cut to the k asked for and given the report.
  double tau = 0.0;
  Eigen::Index found = 0, below = 0;
  const auto complete = [&](Eigenpairs& pairs) {
    const double kth = pairs.values[k - 1];
    tau = kth + 1e-6 * std::abs(kth) + 1e-9 * std::abs(pairs.values[pairs.values.size() - 1]);
    found = (pairs.values.array() < tau).count();
    below = op.count_below(tau);
    report.inertia_checked = below >= 0;
    // Fewer below tau than found: a spurious copy (a Lanczos ghost; seen from a shift inside the
    // spectrum, a second constant mode). More: a missed one.
    if (below >= 0 && below != found) return false;
    pairs.values.conservativeResize(k);
    pairs.vectors.conservativeResize(Eigen::NoChange, k);
    pairs.report = report;
    return true;
  };
  // seqsim's Lanczos on request, first; Spectra's when it does not converge or misses an
  // eigenvalue, with the same margins and retries as without it. Without restarts no margin is
  // needed to keep the wanted pairs in the subspace: it converges the k pairs, and the inertia
  // check still finds any eigenvalue it missed.
  if (options.method == EigenMethod::Lanczos) {
    // Inside the wanted spectrum first (fewer steps; see lanczos_shift), then from below it.
    // (Only over an LDL^T: CHOLMOD's LLT cannot factorise the indefinite W - sigma B.)
    std::vector<double> shifts;
    if (std::is_same_v<Solver, LDLT> && options.lanczos_shift > 0.0)
      if (const std::optional<double> shift = inside_shift(op, B, k, options.lanczos_shift)) shifts.push_back(*shift);
    shifts.push_back(below_spectrum);
    for (const double shift : shifts)
      if (std::optional<Eigenpairs> pairs = lanczos_solve(op, W, B, k, shift, options, report)) {
        report.method = "lanczos-shift-invert";
        if (complete(*pairs)) return std::move(*pairs);
      }
  }
  report.method = "spectra-shift-invert";
  report.shift = below_spectrum;
  Eigen::Index margin = std::max<Eigen::Index>(8, k / 10);
  for (int attempt = 0;; ++attempt) {
    const Eigen::Index nev = std::min(k + margin, n - 1);
    Eigenpairs pairs = spectra_solve(op, b_op, n, nev, options, report);
    if (complete(pairs)) return pairs;
    if (attempt == 2 || nev == n - 1)
      throw NumericalError("eigen solve: " + std::to_string(below) + " eigenvalues lie below " + std::to_string(tau) +
                           " but Lanczos found " + std::to_string(found) + " (repeated eigenvalues); try more eigenpairs");
    margin *= 4;
  }
}

}  // namespace

bool have_cholmod() {
#ifdef SEQSIM_HAVE_CHOLMOD
  return true;
#else
  return false;
#endif
}

Eigenpairs smallest_eigenpairs(const SparseMatrix& W, const Eigen::VectorXd& B, const EigenSolveOptions& options) {
  const auto start = Clock::now();
  const Eigen::Index n = W.rows();
  if (W.cols() != n || B.size() != n)
    throw NumericalError("eigen solve: W is " + std::to_string(W.rows()) + " x " + std::to_string(W.cols()) +
                         " but B has " + std::to_string(B.size()) + " entries");
  if (n == 0) throw NumericalError("eigen solve: empty operator");
  if (!B.allFinite() || !(B.minCoeff() > 0.0))
    throw NumericalError("eigen solve: the inner product B must be positive and finite everywhere");
  if (options.eigenpairs < 1) throw NumericalError("eigen solve: eigenpairs must be at least 1");
  if (!(options.relative_shift > 0.0)) throw NumericalError("eigen solve: relative_shift must be positive");
  if (!(options.lanczos_shift >= 0.0) || !std::isfinite(options.lanczos_shift))
    throw NumericalError("eigen solve: lanczos_shift must be finite and not negative");
  const Eigen::Index k = std::min<Eigen::Index>(options.eigenpairs, n);
  const bool dense = options.method == EigenMethod::Dense || k >= n ||
                     ((options.method == EigenMethod::Automatic || options.method == EigenMethod::Lanczos) &&
                      (n <= 400 || 2 * k >= n));
  Eigenpairs pairs;
  if (dense) {
    pairs = dense_solve(W, B, k, -options.relative_shift / B.sum());
  } else {
    // Automatic = Eigen: the factorisation is under 2% of a solve (Lanczos dominates) and
    // CHOLMOD measured no faster (docs/descriptors-spectral.md, "Measured").
    const bool cholmod = options.factorization == Factorization::Cholmod;
    if (cholmod) {
#ifdef SEQSIM_HAVE_CHOLMOD
      pairs = sparse_solve<Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower>>(W, B, k, options, "cholmod-llt");
#else
      throw NumericalError("eigen solve: this seqsim was built without CHOLMOD (install libsuitesparse-dev and reconfigure)");
#endif
    } else {
      pairs = sparse_solve<LDLT>(W, B, k, options, "eigen-ldlt");
    }
  }
  // Spectra returns the shift-invert order (descending): sorted above. Normalise in the B inner product.
  for (Eigen::Index j = 0; j < pairs.vectors.cols(); ++j) {
    const double norm = std::sqrt(pairs.vectors.col(j).cwiseAbs2().dot(B));
    if (!(norm > 0.0) || !std::isfinite(norm)) throw NumericalError("eigen solve: an eigenvector has zero or non-finite norm");
    pairs.vectors.col(j) /= norm;
  }
  if (!pairs.values.allFinite()) throw NumericalError("eigen solve: non-finite eigenvalues");
  pairs.report.solve_seconds = seconds_since(start);
  return pairs;
}

OperatorEigenbasis operator_eigenbasis(const CotanLaplacian& op, const Eigen::VectorXd& density,
                                       const EigenSolveOptions& options) {
  const Eigen::Index n = op.mass.size();
  if (density.size() != 0 && density.size() != n)
    throw NumericalError("eigen solve: the density has " + std::to_string(density.size()) + " entries for " +
                         std::to_string(n) + " vertices");
  std::vector<int> reduced(static_cast<std::size_t>(n), -1);
  std::vector<Eigen::Index> original;
  for (Eigen::Index v = 0; v < n; ++v)
    if (op.active[v]) {
      reduced[static_cast<std::size_t>(v)] = static_cast<int>(original.size());
      original.push_back(v);
    }
  const auto r = static_cast<Eigen::Index>(original.size());
  Eigen::VectorXd B(r);
  for (Eigen::Index i = 0; i < r; ++i) {
    const Eigen::Index v = original[static_cast<std::size_t>(i)];
    B[i] = op.mass[v] * (density.size() ? density[v] : 1.0);
  }
  SparseMatrix W;
  if (r == n) {
    W = op.W;
  } else {
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(static_cast<std::size_t>(op.W.nonZeros()));
    for (int col = 0; col < op.W.outerSize(); ++col)
      for (SparseMatrix::InnerIterator it(op.W, col); it; ++it) {
        const int a = reduced[static_cast<std::size_t>(it.row())], b = reduced[static_cast<std::size_t>(it.col())];
        if (a >= 0 && b >= 0) entries.emplace_back(a, b, it.value());
      }
    W.resize(r, r);
    W.setFromTriplets(entries.begin(), entries.end());
  }
  Eigenpairs pairs = smallest_eigenpairs(W, B, options);
  OperatorEigenbasis basis;
  basis.values = std::move(pairs.values);
  basis.vectors = Eigen::MatrixXd::Zero(n, basis.values.size());
  basis.B = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < r; ++i) {
    const Eigen::Index v = original[static_cast<std::size_t>(i)];
    basis.vectors.row(v) = pairs.vectors.row(i);
    basis.B[v] = B[i];
  }
  basis.zero_modes = static_cast<int>(std::min<Eigen::Index>(op.report.components, basis.values.size()));
  basis.report = pairs.report;
  return basis;
}

}  // namespace seqsim
