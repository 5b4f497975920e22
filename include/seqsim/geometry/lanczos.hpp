#pragma once
/// \file
/// The largest eigenpairs of an operator that is self-adjoint in a diagonal inner product
/// <x, y> = x^T diag(b) y, by the Lanczos iteration without restarts and with partial
/// reorthogonalisation (Simon, "The Lanczos algorithm with partial reorthogonalization", Math.
/// Comp. 42, 1984): the loss of orthogonality of each new Lanczos vector against the earlier ones
/// is estimated by Simon's recurrence, and the vector is orthogonalised against earlier ones
/// (classical Gram-Schmidt, repeated once when it cancels) only when an estimate passes sqrt(eps),
/// and then the next one as well; against all earlier ones, or by default only those whose
/// estimates say they need it (Larsen, "Lanczos bidiagonalization with partial
/// reorthogonalization", 1998, section 3.2). Semi-orthogonality keeps the Ritz values as accurate as full
/// reorthogonalisation would (no spurious copies), at a fraction of its memory traffic.
///
/// The eigen solver (eigen_solver.hpp) runs it on the shift-invert operator and falls back to
/// Spectra's restarted Lanczos when it does not converge within its steps.

#include <Eigen/Core>
#include <cstdint>
#include <functional>

namespace seqsim {

/// The eigenvalues of the symmetric tridiagonal matrix T (diagonal \p diagonal, m entries; off
/// diagonal \p off_diagonal, m - 1 entries) and the last component of each normalised eigenvector,
/// in the same (unspecified) order: implicit QL with Wilkinson shifts whose rotations are applied to
/// the last row only, O(m^2). These are what Lanczos' convergence test needs: the residual of a
/// Ritz pair is |beta_m| |last component|. \return false when QL does not converge (30 sweeps for
/// one eigenvalue).
bool tridiagonal_eigenvalues_and_last_components(const Eigen::VectorXd& diagonal, const Eigen::VectorXd& off_diagonal,
                                                 Eigen::VectorXd& values, Eigen::VectorXd& last_components);

struct LanczosOptions {
  /// How many of the largest eigenpairs are wanted. \pre >= 1.
  Eigen::Index wanted = 1;
  /// Most Lanczos vectors (operator applications); more than the dimension is clamped to it.
  Eigen::Index max_steps = 0;
  /// Ritz pair i has converged when |beta_m s_mi| < tolerance max(|theta_i|, eps^(2/3)) (Spectra's test).
  double tolerance = 1e-10;
  /// First convergence test after this many steps (0: 2 wanted + 1), then every check_interval.
  Eigen::Index first_check = 0;
  Eigen::Index check_interval = 10;
  /// Seed of the start vector (uniform in [-1/2, 1/2) per entry): the same seed, the same result.
  std::uint64_t seed = 1;
  /// Orthogonalise only against the runs of earlier vectors whose estimate passes eps^(3/4)
  /// around those that pass sqrt(eps) (Larsen's modified partial reorthogonalisation, as in
  /// PROPACK), instead of against all of them: the same semi-orthogonality at less memory traffic
  /// (a 42k-vertex Laplacian's solve 1.3x faster). false: against all.
  bool selective = true;
  /// Rank the Ritz values by -1/theta instead of by theta. For a shift-invert operator
  /// (A - sigma B)^-1 B with sigma inside the spectrum, the wanted smallest eigenvalues
  /// lambda = sigma + 1/theta lie on both sides of sigma (theta < 0 below it), at both ends of
  /// the operator's spectrum; ranked by -1/theta, they come in ascending lambda. When
  /// every theta is positive this is the same ranking as by theta.
  bool by_inverse = false;
};

struct LanczosResult {
  /// Whether all wanted pairs converged; when false, values and vectors are empty.
  bool converged = false;
  Eigen::VectorXd values;   ///< wanted eigenvalues, largest first (by_inverse: largest -1/theta first)
  /// n x wanted, orthonormal in the inner product: the Ritz vectors of the semi-orthogonal basis
  /// (orthonormal to about sqrt(eps)) after one Cholesky QR step (to rounding).
  Eigen::MatrixXd vectors;
  int steps = 0;            ///< operator applications
  int reorthogonalizations = 0;
  /// Earlier vectors orthogonalised against, summed over the reorthogonalisations and their passes.
  std::int64_t reorthogonalized_columns = 0;
};

/// y = A x for n-vectors, A self-adjoint in the inner product diag(\p b).
using LinearOperator = std::function<void(const double* x, double* y)>;

/// The options.wanted largest eigenpairs of \p apply (by_inverse: of largest -1/theta).
/// Deterministic: the same operator and options give the same result bit for bit. Does not
/// converge (converged == false) when the Krylov space becomes invariant before enough pairs have
/// converged, max_steps is reached, or the converged Ritz vectors are more than 1e-5 from
/// orthonormal (a ghost copy of an eigenvector standing in for a missed one).
/// \pre \p b positive, options.wanted < b.size().
LanczosResult lanczos_largest(const LinearOperator& apply, const Eigen::VectorXd& b, const LanczosOptions& options);

}  // namespace seqsim
