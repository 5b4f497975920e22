#pragma once
/// \file
/// A Gaussian mixture dictionary with diagonal covariances, fitted by EM, and the two encodings
/// of a set of local descriptors built on it: the Fisher Vector and the Super Vector.
///
/// - EM for diagonal GMMs as in Sanchez, Perronnin, Mensink, Verbeek, "Image classification with
///   the Fisher vector: theory and practice", IJCV 2013, section 2.3 and appendix (which VLFeat,
///   the KLBO paper's implementation, follows), with seeded k-means++ initialisation and a
///   variance floor.
/// - Fisher Vector: KLBO paper eqs. 30 to 33 (Perronnin, Sanchez, Mensink, ECCV 2010), size 2DK,
///   with the "improved" power and L2 normalisation of that paper as an option.
/// - Super Vector: KLBO paper eqs. 34, 35 (Zhou, Yu, Zhang, Huang, ECCV 2010), size K(D + 1).
///
/// Every sum over local descriptors carries a weight per descriptor (weights summing to 1):
/// 1/T for each of T vertices as in the paper, or vertex areas for a surface average.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace seqsim {

/// K components in D dimensions.
struct GaussianMixture {
  Eigen::VectorXd weights;    ///< K mixture weights, summing to 1
  Eigen::MatrixXd means;      ///< K x D
  Eigen::MatrixXd variances;  ///< K x D diagonal covariances (sigma^2)

  Eigen::Index components() const { return weights.size(); }
  Eigen::Index dimensions() const { return means.cols(); }
};

struct GmmOptions {
  /// K; the KLBO paper's settings: 38.
  int components = 38;
  int max_iterations = 100;
  /// Stop when the mean log-likelihood per sample improves by less than this (absolute).
  double tolerance = 1e-6;
  /// Floor on every variance, as a fraction of the largest variance of any dimension over the
  /// whole sample (VLFeat bounds covariances below in the same spirit); each dimension's own
  /// floor is also 1e-3 of its variance over the sample. Keeps components from collapsing on
  /// repeated descriptors and nearly constant dimensions from dominating an encoding.
  double variance_floor = 1e-4;
  /// Seed of the k-means++ initialisation: same data and seed, same mixture.
  std::uint64_t seed = 1;
};

struct GmmFit {
  GaussianMixture mixture;
  /// Mean log-likelihood per sample (weighted) after initialisation and after each EM iteration;
  /// EM never decreases it.
  std::vector<double> log_likelihood;
  int iterations = 0;
  bool converged = false;
};

/// Fits a K-component diagonal GMM to the rows of \p X (T x D) with sample weights \p weights
/// (T, non-negative, not all zero; empty = equal weights). K is clamped to the number of
/// samples with positive weight.
/// \throw NumericalError on an empty sample or non-finite values.
GmmFit fit_gaussian_mixture(const Eigen::MatrixXd& X, const Eigen::VectorXd& weights, const GmmOptions& options = {});

/// T x K posteriors gamma_tk = w_k N(x_t; mu_k, Sigma_k) / sum_j w_j N(x_t; mu_j, Sigma_j)
/// (computed in log space). The KLBO paper's eq. 30 prints the ratio of the Gaussians'
/// exponentials alone; the full posterior with weights and normalisers is what EM, VLFeat and
/// Sanchez et al. use, and it reduces to eq. 30 for equal weights and variances.
Eigen::MatrixXd gmm_posteriors(const GaussianMixture& gmm, const Eigen::MatrixXd& X);

/// Mean log-likelihood of the rows of \p X under \p gmm, weighted by \p weights (empty = equal).
double gmm_mean_log_likelihood(const GaussianMixture& gmm, const Eigen::MatrixXd& X, const Eigen::VectorXd& weights);

/// What both encodings read of a sample: with p the normalised sample weights, gamma the
/// posteriors and m = sum_t p_t x_t, the zeroth, first and second moments about m,
/// S0_k = sum_t p_t gamma_tk, S1_k = sum_t p_t gamma_tk (x_t - m), S2_k = ... (x_t - m)^2, and
/// the means about m (centring first keeps the expansions of (x - mu)^2 well-conditioned).
/// Computing them once lets a Fisher and a super vector of one frame share the posteriors.
struct PosteriorMoments {
  Eigen::VectorXd s0;             ///< K
  Eigen::MatrixXd s1, s2;         ///< K x D
  Eigen::MatrixXd centred_means;  ///< K x D: mu_k - m
};

/// The moments of the rows of \p X (T x D) under \p gmm, weighted by \p weights (empty = 1/T).
PosteriorMoments posterior_moments(const GaussianMixture& gmm, const Eigen::MatrixXd& X, const Eigen::VectorXd& weights);

/// Fisher Vector of the rows of \p X (KLBO paper eqs. 31 to 33), with 1/T replaced by the sample
/// weights (empty = 1/T): [u_1 .. u_K, v_1 .. v_K], u_k and v_k of size D each,
///   u_jk = 1/sqrt(w_k) sum_t p_t gamma_tk (x_tj - mu_jk) / sigma_jk,
///   v_jk = 1/sqrt(2 w_k) sum_t p_t gamma_tk [((x_tj - mu_jk) / sigma_jk)^2 - 1].
/// \param improved apply sign(z) sqrt|z| then L2 normalisation (Perronnin et al. 2010).
/// \return 2 D K values.
Eigen::VectorXd fisher_vector(const GaussianMixture& gmm, const Eigen::MatrixXd& X, const Eigen::VectorXd& weights,
                              bool improved);
/// The same from the sample's moments (posterior_moments).
Eigen::VectorXd fisher_vector(const GaussianMixture& gmm, const PosteriorMoments& moments, bool improved);

/// Super Vector of the rows of \p X (KLBO paper eqs. 34, 35; Zhou et al. 2010):
/// [s_1, u_1, .., s_K, u_K] with p_k = sum_t p_t gamma_tk, s_k = s sqrt(p_k),
/// u_k = 1/sqrt(p_k) sum_t p_t gamma_tk (x_t - mu_k). Eq. 34 as printed omits the 1/T inside u_k;
/// Zhou et al.'s definition has it (it is what makes s_k = s sqrt(p_k)), and so does this.
/// Components no sample reaches (p_k = 0) give zeros.
/// \param s the weight of the mass terms, \param normalize L2-normalise the result.
/// \return K (D + 1) values.
Eigen::VectorXd super_vector(const GaussianMixture& gmm, const Eigen::MatrixXd& X, const Eigen::VectorXd& weights,
                             double s, bool normalize);
/// The same from the sample's moments (posterior_moments).
Eigen::VectorXd super_vector(const GaussianMixture& gmm, const PosteriorMoments& moments, double s, bool normalize);

}  // namespace seqsim
