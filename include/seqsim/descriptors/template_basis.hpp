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
/// Diffusion wavelets (7.2) are not implemented (see docs/descriptors-template.md).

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

/// c_i = (g - mean)^T diag(B) v_i / unit. \pre g.size() == #T.
Eigen::VectorXd expansion_coefficients(const TemplateBasis& basis, const Eigen::VectorXd& g);

}  // namespace seqsim
