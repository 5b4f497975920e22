#pragma once
/// \file
/// The third step of the template framework ("A versatile framework for shape description",
/// ../shared/papers, section 7): an orthonormal basis of functions on the template's vertices
/// and the expansion coefficients of a mapped function g in it.
///
/// - Laplace-Beltrami eigenbasis (7.1): W v = lambda diag(B) v on the template, from the shared
///   cotangent operator and eigen solver (geometry/laplacian.hpp, geometry/eigen_solver.hpp);
///   B the mixed Voronoi areas; coefficients c_i = g^T diag(B) v_i.
/// - PCA basis (7.3): principal components of the mapped functions of a sample of models, here
///   orthonormal in the same area inner product (the paper samples the template area-uniformly
///   and uses the plain dot product, which is the same inner product); coefficients of g minus
///   the sample mean.
/// - Diffusion wavelets (7.2; Coifman, Maggioni, "Diffusion wavelets", ACHA 21, 2006): a
///   multi-scale orthonormal basis from the dyadic powers of a diffusion operator on T, by
///   rank-revealing QR at each level; the coarsest scaling functions first.

#include <vector>

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

struct TemplateBasis {
  Eigen::MatrixXd vectors;  ///< #T x m, orthonormal in the B inner product: vectors^T diag(B) vectors = I
  Eigen::VectorXd B;        ///< #T vertex areas (the inner product's diagonal)
  /// m: the eigenvalues (LBO, ascending, first ~0) or the sample variances (PCA, descending).
  Eigen::VectorXd values;
  Eigen::VectorXd mean;     ///< #T, subtracted from g before the expansion (PCA: the sample mean; LBO: 0)
  /// The paper's a (section 9, implementation): the first coefficient of the constant 1, so that
  /// the template's own descriptor (1, 0, ..., 0) after dividing by it. LBO: 1^T B v_1 =
  /// sqrt(area); PCA: sqrt(area), the norm of 1.
  double unit = 1.0;
};

/// The first \p m Laplace-Beltrami eigenvectors of \p mesh (clamped to #T), the first one the
/// positive constant (on a template of several components the zero modes are rotated so that it
/// is). \throw NumericalError when the operator or the eigen solve fails.
TemplateBasis laplace_beltrami_basis(const TriangleSoup& mesh, int m);

/// The PCA basis of \p functions (each #T values on \p mesh's vertices): the mean and the first
/// min(m, rank) principal directions, each made to have a positive largest entry.
/// \throw NumericalError when there are no functions or their sizes differ from #T.
TemplateBasis pca_basis(const TriangleSoup& mesh, const std::vector<Eigen::VectorXd>& functions, int m);

struct DiffusionWaveletOptions {
  /// Relative precision of the rank-revealing QR at every level (Coifman and Maggioni's epsilon):
  /// a direction whose pivot falls below precision x the largest leaves the scaling space.
  double precision = 1e-4;
  /// Levels at most (dyadic powers T^(2^j), j < max_levels); the construction also stops when a
  /// level keeps at most one scaling function.
  int max_levels = 40;
};

/// Diffusion wavelets on \p mesh, in the area inner product: the diffusion operator is
/// T = I - S / lambda_max(S), S = diag(B)^-1/2 W diag(B)^-1/2 from the cotangent Laplacian (local,
/// symmetric, spectrum in [0, 1]; the paper's Gaussian kernel on sampled points plays the same
/// role). Level j: V_{j+1} = the range of T^(2^j) on V_j by QR with column pivoting, W_j its
/// orthogonal complement in V_j (the remaining Householder directions). Basis order: the scaling
/// functions of the last level V_M, then the wavelets W_{M-1}, ..., W_0 (coarse to fine; within a
/// level, in pivot order). values = the level of each function (M for V_M, j for W_j), for the
/// weighting e^(t l_i). The first \p m are kept. unit = sqrt(area).
/// \throw NumericalError when the operator fails.
TemplateBasis diffusion_wavelet_basis(const TriangleSoup& mesh, int m, const DiffusionWaveletOptions& options = {});

/// c_i = (g - mean)^T diag(B) v_i / unit. \pre g.size() == #T.
Eigen::VectorXd expansion_coefficients(const TemplateBasis& basis, const Eigen::VectorXd& g);

}  // namespace seqsim
