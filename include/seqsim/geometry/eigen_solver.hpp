#pragma once
/// \file
/// The k smallest eigenpairs of the generalised symmetric problem W phi = lambda B phi, B a
/// positive diagonal: Lanczos in shift-invert mode, (W - sigma B)^-1 B phi = phi / (lambda - sigma),
/// over a sparse Cholesky factorisation of W - sigma B (Eigen's SimplicialLDLT; CHOLMOD's
/// supernodal LLT on request when built with it). The Lanczos iteration is Spectra's (Qiu,
/// libspectra: implicitly restarted, every vector reorthogonalised), or on request seqsim's own
/// (lanczos.hpp: no restarts, reorthogonalised only when Simon's estimates ask; Spectra's where
/// it does not converge), which does the same solves with much less memory traffic.
///
/// This is the one spectral solver of seqsim: the spectral signatures (descriptors/spectral_*)
/// and the template descriptors (Laplace-Beltrami eigenbasis of a template) both use it, the
/// latter through operator_eigenbasis() on a cotan_laplacian().

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <string>
#include <vector>

#include "seqsim/geometry/laplacian.hpp"

namespace seqsim {

enum class EigenMethod {
  Automatic,  ///< dense for small problems (n <= 400 or k >= n / 2), else sparse shift-invert
  Sparse,     ///< Spectra shift-invert over a sparse Cholesky factorisation
  /// As Automatic, but the sparse path runs seqsim's Lanczos (partial reorthogonalisation, no
  /// restarts) first, shifted inside the wanted spectrum (lanczos_shift) and then, if that fails,
  /// below it, and Spectra's only when neither converges (in 2 k + 16 and 3 k + 16 steps) with
  /// the inertia check's exact count. The same eigenpairs to the tolerance, not bit for
  /// bit; within an exactly repeated eigenvalue another basis.
  Lanczos,
  Dense,      ///< Eigen's dense symmetric solver on B^-1/2 W B^-1/2 (exact; O(n^3), tests)
};

enum class Factorization {
  Automatic,  ///< Eigen: the factorisation is < 2% of a solve, CHOLMOD measured no faster
  Eigen,      ///< Eigen::SimplicialLDLT (AMD ordering)
  Cholmod,    ///< CHOLMOD supernodal LLT; \throw NumericalError when seqsim was built without it
};

struct EigenSolveOptions {
  /// k, the number of smallest eigenpairs; more than n is clamped to n.
  int eigenpairs = 100;
  /// The shift is sigma = -relative_shift / sum(B): below zero (so W - sigma B is positive
  /// definite although W is singular) and, in units of the spectrum, far below lambda_2
  /// (lambda_2 sum(B) is about 25 on a sphere, near 1 on long thin shapes).
  double relative_shift = 1e-2;
  /// seqsim's Lanczos (EigenMethod::Lanczos) shifts into the wanted spectrum first, to sigma =
  /// lanczos_shift x 4 pi k / sum(B): by Weyl's law the k-th eigenvalue of a surface is near
  /// 4 pi k / area (within 6% on the shared captures at k = 100), so 0.5 puts sigma about half
  /// way up the wanted eigenvalues. They then lie at both ends of the shift-invert spectrum, and
  /// converge in about 30% fewer steps than from below the spectrum (docs/descriptors-spectral.md).
  /// W - sigma B is then indefinite, and its LDL^T (no pivoting) is used only while max |L_ij| <=
  /// 1e3; otherwise 0.9 and then 0.8 times that sigma are tried. When all three fail, or the solve
  /// does not converge, it starts again from below the spectrum. 0 = only from below.
  double lanczos_shift = 0.5;
  /// Lanczos subspace size; 0 = min(n, max(2k + 1, k + 32)) (Spectra advises ncv >= 2k).
  int subspace = 0;
  int max_iterations = 1000;
  /// Spectra's relative convergence tolerance on the Ritz values.
  double tolerance = 1e-10;
  EigenMethod method = EigenMethod::Automatic;
  Factorization factorization = Factorization::Automatic;
};

/// How a solve went (for reports and benchmarks).
struct EigenSolveReport {
  std::string method;         ///< "dense", "spectra-shift-invert" or "lanczos-shift-invert"
  std::string factorization;  ///< "eigen-ldlt", "cholmod-llt" or "" (dense)
  double shift = 0.0;         ///< of the factorisation whose solves gave the pairs
  int subspace = 0;
  int iterations = 0;          ///< Spectra restarts
  int operations = 0;          ///< factorised solves
  int reorthogonalizations = 0;  ///< of seqsim's Lanczos (every step in Spectra's)
  /// The count of eigenvalues below the k-th was verified by Sylvester's inertia (sparse path).
  bool inertia_checked = false;
  double factor_seconds = 0.0;
  double solve_seconds = 0.0;  ///< the whole call
};

struct Eigenpairs {
  Eigen::VectorXd values;   ///< k eigenvalues in ascending order
  Eigen::MatrixXd vectors;  ///< n x k, B-orthonormal: vectors^T B vectors = I
  EigenSolveReport report;
};

/// The k smallest eigenpairs of W phi = lambda B phi. The sparse path computes k + max(8, k/10)
/// pairs with Spectra (k with seqsim's Lanczos, which does not restart) and checks with
/// Sylvester's law of inertia (an LDL^T of W - tau B, tau just above the k-th) that none below
/// the k-th is missing: single-vector Lanczos can miss a copy of an exactly repeated eigenvalue
/// (symmetric meshes); on a miss it retries with Spectra and a larger margin.
/// \param W n x n symmetric positive semidefinite; \param B n positive entries (the diagonal).
/// \throw NumericalError when B has a non-positive entry, the factorisation fails or the
/// Lanczos iteration does not converge (after one retry with a doubled subspace).
Eigenpairs smallest_eigenpairs(const Eigen::SparseMatrix<double>& W, const Eigen::VectorXd& B,
                               const EigenSolveOptions& options = {});

/// Whether this build of seqsim has CHOLMOD.
bool have_cholmod();

/// An eigenbasis of a mesh operator, vertex-indexed.
struct OperatorEigenbasis {
  Eigen::VectorXd values;   ///< k ascending eigenvalues (the first `zero_modes` are ~0)
  Eigen::MatrixXd vectors;  ///< #V x k, orthonormal in the B inner product; 0 on inactive vertices
  Eigen::VectorXd B;        ///< #V diagonal of the inner product: mass (x density); 0 on inactive vertices
  int zero_modes = 0;       ///< one per connected component (constant on it)
  EigenSolveReport report;
};

/// Eigenbasis of W phi = lambda diag(mass .* density) phi on the active vertices of \p op:
/// the Laplace-Beltrami operator for density = 1 (an empty vector), the KLBO for
/// density = kinetic_density(H, area). \pre density empty or of size #V with positive entries.
OperatorEigenbasis operator_eigenbasis(const CotanLaplacian& op, const Eigen::VectorXd& density,
                                       const EigenSolveOptions& options = {});

}  // namespace seqsim
