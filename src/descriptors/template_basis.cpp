#include "seqsim/descriptors/template_basis.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <string>

#include "seqsim/core/error.hpp"
#include "seqsim/geometry/eigen_solver.hpp"
#include "seqsim/geometry/laplacian.hpp"

namespace seqsim {

TemplateBasis laplace_beltrami_basis(const TriangleSoup& mesh, int m) {
  const CotanLaplacian op = cotan_laplacian(mesh);
  if (op.report.unreferenced_vertices > 0)
    throw NumericalError("template: " + std::to_string(op.report.unreferenced_vertices) +
                         " vertices are in no face (remove them from the template)");
  EigenSolveOptions options;
  options.eigenpairs = m;
  OperatorEigenbasis eigen = operator_eigenbasis(op, Eigen::VectorXd(), options);
  TemplateBasis basis;
  basis.B = eigen.B;
  basis.values = eigen.values;
  basis.vectors = std::move(eigen.vectors);
  // Several components: the zero modes span the component indicators in some rotation. Rotate
  // them (Gram-Schmidt in B) so that the first is the global constant 1 / sqrt(area): then the
  // template's own g = 1 has the descriptor (1, 0, ..., 0) whatever the template.
  const int zero = std::min<int>(eigen.zero_modes, static_cast<int>(basis.vectors.cols()));
  if (zero > 1) {
    Eigen::MatrixXd modes = basis.vectors.leftCols(zero);
    const Eigen::VectorXd ones = Eigen::VectorXd::Ones(basis.B.size());
    Eigen::MatrixXd rotated(modes.rows(), zero);
    rotated.col(0) = ones / std::sqrt(basis.B.sum());
    int kept = 1;
    for (int j = 0; j < zero && kept < zero; ++j) {
      Eigen::VectorXd v = modes.col(j);
      for (int i = 0; i < kept; ++i) v -= rotated.col(i) * rotated.col(i).dot(basis.B.cwiseProduct(v));
      const double norm = std::sqrt(v.dot(basis.B.cwiseProduct(v)));
      if (norm > 1e-8) rotated.col(kept++) = v / norm;
    }
    basis.vectors.leftCols(kept) = rotated.leftCols(kept);
  }
  if (basis.vectors.col(0).sum() < 0.0) basis.vectors.col(0) *= -1.0;
  basis.mean = Eigen::VectorXd::Zero(basis.B.size());
  basis.unit = basis.B.dot(basis.vectors.col(0));
  if (!(basis.unit > 0.0)) throw NumericalError("template: the first eigenvector has no constant part");
  return basis;
}

TemplateBasis pca_basis(const TriangleSoup& mesh, const std::vector<Eigen::VectorXd>& functions, int m) {
  if (functions.empty()) throw NumericalError("PCA basis: no sample functions");
  const CotanLaplacian op = cotan_laplacian(mesh);
  const Eigen::Index n = mesh.V.rows();
  TemplateBasis basis;
  basis.B = op.mass;
  if ((basis.B.array() <= 0.0).any()) throw NumericalError("PCA basis: a template vertex has zero area");
  basis.mean = Eigen::VectorXd::Zero(n);
  for (const Eigen::VectorXd& f : functions) {
    if (f.size() != n) throw NumericalError("PCA basis: a sample function does not match the template");
    basis.mean += f;
  }
  basis.mean /= static_cast<double>(functions.size());
  // Orthonormal in diag(B): the left singular vectors Q of diag(sqrt B) U, v = diag(1/sqrt B) Q.
  const Eigen::VectorXd root = basis.B.cwiseSqrt();
  Eigen::MatrixXd U(n, static_cast<Eigen::Index>(functions.size()));
  for (std::size_t k = 0; k < functions.size(); ++k)
    U.col(static_cast<Eigen::Index>(k)) = root.cwiseProduct(functions[k] - basis.mean);
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(U, Eigen::ComputeThinU);
  const Eigen::VectorXd sigma = svd.singularValues();
  Eigen::Index rank = 0;
  while (rank < sigma.size() && sigma[rank] > 1e-10 * std::max(sigma[0], 1e-300)) ++rank;
  const Eigen::Index kept = std::min<Eigen::Index>(m, rank);
  basis.vectors.resize(n, kept);
  basis.values.resize(kept);
  for (Eigen::Index i = 0; i < kept; ++i) {
    Eigen::VectorXd v = svd.matrixU().col(i).cwiseQuotient(root);
    Eigen::Index largest = 0;
    v.cwiseAbs().maxCoeff(&largest);
    if (v[largest] < 0.0) v = -v;
    basis.vectors.col(i) = v;
    basis.values[i] = sigma[i] * sigma[i] / static_cast<double>(functions.size());
  }
  basis.unit = std::sqrt(basis.B.sum());
  return basis;
}

TemplateBasis diffusion_wavelet_basis(const TriangleSoup& mesh, int m, const DiffusionWaveletOptions& options) {
  const CotanLaplacian op = cotan_laplacian(mesh);
  const Eigen::Index n = mesh.V.rows();
  TemplateBasis basis;
  basis.B = op.mass;
  if ((basis.B.array() <= 0.0).any()) throw NumericalError("diffusion wavelets: a template vertex has zero area");
  // S = B^-1/2 W B^-1/2: symmetric, PSD; its coordinates u = B^1/2 g turn the area inner product
  // into the dot product, so an orthonormal phi gives a B-orthonormal function B^-1/2 phi.
  const Eigen::VectorXd inverse_root = basis.B.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd S = inverse_root.asDiagonal() * Eigen::MatrixXd(op.W) * inverse_root.asDiagonal();
  const double largest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  if (!(largest > 0.0)) throw NumericalError("diffusion wavelets: the template's operator is zero");
  Eigen::MatrixXd T = Eigen::MatrixXd::Identity(n, n) - S / largest;  // on V_0 = R^n, delta basis
  Eigen::MatrixXd scaling = Eigen::MatrixXd::Identity(n, n);           // basis of V_j, original coordinates
  std::vector<Eigen::MatrixXd> wavelets;                                // W_0, W_1, ...
  for (int level = 0; level < options.max_levels && scaling.cols() > 1; ++level) {
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(T);
    const Eigen::VectorXd pivots = qr.matrixR().diagonal().cwiseAbs();
    Eigen::Index rank = 0;
    while (rank < pivots.size() && pivots[rank] > options.precision * pivots[0]) ++rank;
    rank = std::max<Eigen::Index>(rank, 1);
    const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(T.rows(), T.rows());
    wavelets.push_back(scaling * Q.rightCols(T.rows() - rank));  // may be empty: keeps level = index
    const Eigen::MatrixXd kept = Q.leftCols(rank);
    scaling = scaling * kept;
    T = kept.transpose() * (T * T) * kept;  // T^(2^(j+1)) compressed to V_(j+1)
    T = 0.5 * (T + T.transpose());
  }
  // Coarse to fine: V_M, W_(M-1), ..., W_0.
  const Eigen::Index total = std::min<Eigen::Index>(m, n);
  Eigen::MatrixXd phi(n, total);
  basis.values.resize(total);
  Eigen::Index at = 0;
  const auto take = [&](const Eigen::MatrixXd& block, double level) {
    for (Eigen::Index k = 0; k < block.cols() && at < total; ++k, ++at) {
      phi.col(at) = block.col(k);
      basis.values[at] = level;
    }
  };
  take(scaling, static_cast<double>(wavelets.size()));
  for (std::size_t j = wavelets.size(); j-- > 0;) take(wavelets[j], static_cast<double>(j));
  basis.vectors = inverse_root.asDiagonal() * phi.leftCols(at);
  basis.values.conservativeResize(at);
  for (Eigen::Index i = 0; i < at; ++i) {  // a fixed sign: the largest entry positive
    Eigen::Index largest_entry = 0;
    basis.vectors.col(i).cwiseAbs().maxCoeff(&largest_entry);
    if (basis.vectors(largest_entry, i) < 0.0) basis.vectors.col(i) *= -1.0;
  }
  basis.mean = Eigen::VectorXd::Zero(n);
  basis.unit = std::sqrt(basis.B.sum());
  return basis;
}

Eigen::VectorXd expansion_coefficients(const TemplateBasis& basis, const Eigen::VectorXd& g) {
  return basis.vectors.transpose() * basis.B.cwiseProduct(g - basis.mean) / basis.unit;
}

}  // namespace seqsim
