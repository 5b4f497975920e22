#include "seqsim/descriptors/spectral_signatures.hpp"

#include <cmath>
#include <string>

#include "seqsim/core/error.hpp"

namespace seqsim {
namespace {

Eigen::VectorXd linear_samples(double first, double last, int count) {
  if (count < 1) throw NumericalError("spectral signature: at least one sample is needed");
  if (count == 1) return Eigen::VectorXd::Constant(1, first);
  return Eigen::VectorXd::LinSpaced(count, first, last);
}

/// Columns k >= zero_modes of the squared eigenvectors, and f(lambda_k) for them.
template <class F>
Eigen::MatrixXd wave_kernel(const OperatorEigenbasis& basis, const Eigen::VectorXd& energies, double sigma,
                            F&& eigenvalue_term) {
  if (!(sigma > 0.0)) throw NumericalError("wave kernel: the Gaussian width must be positive");
  const Eigen::Index k = basis.values.size(), first = basis.zero_modes;
  if (first >= k) throw NumericalError("wave kernel: the eigenbasis has no non-zero eigenvalue");
  const Eigen::Index used = k - first;
  Eigen::MatrixXd gauss(used, energies.size());
  for (Eigen::Index j = 0; j < energies.size(); ++j)
    for (Eigen::Index i = 0; i < used; ++i) {
      const double d = energies[j] - eigenvalue_term(std::max(basis.values[first + i], 0.0));
      gauss(i, j) = std::exp(-d * d / (2.0 * sigma * sigma));
    }
  // C_e: each energy's filter normalised to unit sum over the eigenvalues (Aubry et al. 2011, eq. 4).
  const Eigen::RowVectorXd sums = gauss.colwise().sum();
  for (Eigen::Index j = 0; j < energies.size(); ++j) {
    if (!(sums[j] > 0.0))
      throw NumericalError("wave kernel: energy " + std::to_string(energies[j]) + " is too far from every eigenvalue");
    gauss.col(j) /= sums[j];
  }
  return basis.vectors.rightCols(used).cwiseAbs2() * gauss;
}

}  // namespace

SpectralRange spectral_range(const OperatorEigenbasis& basis) {
  const Eigen::Index k = basis.values.size();
  if (basis.zero_modes + 1 >= k)
    throw NumericalError("spectral signature: " + std::to_string(k) + " eigenpairs with " +
                         std::to_string(basis.zero_modes) + " zero modes leave fewer than two non-zero eigenvalues");
  SpectralRange range;
  range.first_nonzero = basis.values[basis.zero_modes];
  range.largest = basis.values[k - 1];
  if (!(range.first_nonzero > 0.0) || !(range.largest > range.first_nonzero))
    throw NumericalError("spectral signature: the first non-zero eigenvalue " + std::to_string(range.first_nonzero) +
                         " is not positive or not below the largest " + std::to_string(range.largest));
  return range;
}

Eigen::VectorXd heat_kernel_times(const SpectralRange& range, int count) {
  const double c = 4.0 * std::log(10.0);
  return linear_samples(std::log(c / range.largest), std::log(c / range.first_nonzero), count).array().exp();
}

Eigen::VectorXd wave_kernel_log_energies(const SpectralRange& range, int count) {
  return linear_samples(std::log(range.first_nonzero), std::log(range.largest), count);
}

Eigen::VectorXd improved_wave_kernel_energies(const SpectralRange& range, int count) {
  return linear_samples(std::cbrt(range.first_nonzero), std::cbrt(range.largest), count);
}

Eigen::MatrixXd heat_kernel_signature(const OperatorEigenbasis& basis, const Eigen::VectorXd& times) {
  const Eigen::Index k = basis.values.size();
  Eigen::MatrixXd decay(k, times.size());
  for (Eigen::Index j = 0; j < times.size(); ++j)
    for (Eigen::Index i = 0; i < k; ++i) decay(i, j) = std::exp(-std::max(basis.values[i], 0.0) * times[j]);
  return basis.vectors.cwiseAbs2() * decay;
}

Eigen::MatrixXd scale_invariant_heat_kernel_signature(const OperatorEigenbasis& basis, const Eigen::VectorXd& times,
                                                      int frequencies) {
  return scale_invariant_heat_kernel_signature(heat_kernel_signature(basis, times), frequencies);
}

Eigen::MatrixXd scale_invariant_heat_kernel_signature(const Eigen::MatrixXd& heat, int frequencies) {
  const Eigen::Index t = heat.cols();
  if (t < 2 || frequencies < 1 || frequencies > t - 1)
    throw NumericalError("sihks: need at least two times and 1 .. times - 1 frequencies");
  const Eigen::Index n = heat.rows(), m = t - 1;
  // DFT of the m differences of log h, as real and imaginary parts.
  Eigen::MatrixXd cosines(m, frequencies), sines(m, frequencies);
  for (Eigen::Index j = 0; j < m; ++j)
    for (int f = 0; f < frequencies; ++f) {
      const double angle = 2.0 * M_PI * static_cast<double>(f) * static_cast<double>(j) / static_cast<double>(m);
      cosines(j, f) = std::cos(angle);
      sines(j, f) = std::sin(angle);
    }
  // One std::log per value (each is used twice), column by column as the matrices are stored.
  Eigen::MatrixXd logs(n, t);
  for (Eigen::Index j = 0; j < t; ++j)
    for (Eigen::Index v = 0; v < n; ++v) logs(v, j) = std::log(heat(v, j));
  Eigen::MatrixXd differences = logs.rightCols(m) - logs.leftCols(m);
  const Eigen::VectorXd coldest = heat.rowwise().minCoeff();
  for (Eigen::Index v = 0; v < n; ++v)
    if (!(coldest[v] > 0.0)) differences.row(v).setZero();  // inactive vertex: no heat, signature 0
  const Eigen::MatrixXd re = differences * cosines, im = differences * sines;
  return (re.cwiseAbs2() + im.cwiseAbs2()).cwiseSqrt();
}

Eigen::MatrixXd wave_kernel_signature(const OperatorEigenbasis& basis, const Eigen::VectorXd& log_energies,
                                      double sigma) {
  return wave_kernel(basis, log_energies, sigma, [](double lambda) { return std::log(lambda); });
}

Eigen::MatrixXd improved_wave_kernel_signature(const OperatorEigenbasis& basis, const Eigen::VectorXd& cbrt_energies,
                                               double sigma, const Eigen::VectorXd& curvature_term) {
  if (curvature_term.size() != basis.vectors.rows())
    throw NumericalError("iwks: the curvature term has " + std::to_string(curvature_term.size()) + " entries for " +
                         std::to_string(basis.vectors.rows()) + " vertices");
  Eigen::MatrixXd signature = wave_kernel(basis, cbrt_energies, sigma, [](double lambda) { return std::cbrt(lambda); });
  signature.colwise() += curvature_term;
  return signature;
}

double iwks_curvature_scale(const Eigen::VectorXd& max_curvature, const Eigen::VectorXd& weights) {
  if (max_curvature.size() != weights.size()) throw NumericalError("iwks: curvature and weights differ in size");
  double sum = 0.0, absolute = 0.0, total = 0.0;
  for (Eigen::Index v = 0; v < weights.size(); ++v)
    if (weights[v] > 0.0) {
      sum += weights[v] * max_curvature[v];
      absolute += weights[v] * std::abs(max_curvature[v]);
      total += weights[v];
    }
  if (!(total > 0.0) || !std::isfinite(sum) || !std::isfinite(absolute))
    throw NumericalError("iwks: the surface has no vertex of positive area or a non-finite curvature");
  const double mean = sum / total;
  if (mean > 0.0) return mean;  // the paper's mean(c)
  return absolute / total;      // 0 only for a flat surface
}

Eigen::VectorXd iwks_curvature_term(const Eigen::VectorXd& max_curvature, const Eigen::VectorXd& weights, double beta) {
  const double scale = iwks_curvature_scale(max_curvature, weights);
  Eigen::VectorXd term = Eigen::VectorXd::Zero(weights.size());
  if (scale > 0.0)
    for (Eigen::Index v = 0; v < weights.size(); ++v)
      if (weights[v] > 0.0) term[v] = beta * max_curvature[v] / scale;
  return term;
}

}  // namespace seqsim
