#include "seqsim/descriptors/gaussian_mixture.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"

namespace seqsim {
namespace {

constexpr double minus_infinity = -std::numeric_limits<double>::infinity();

/// Sample weights normalised to sum 1 (equal weights when \p weights is empty).
Eigen::VectorXd normalised_weights(const Eigen::MatrixXd& X, const Eigen::VectorXd& weights) {
  const Eigen::Index t = X.rows();
  if (t == 0) throw NumericalError("gmm: no samples");
  if (weights.size() == 0) return Eigen::VectorXd::Constant(t, 1.0 / static_cast<double>(t));
  if (weights.size() != t)
    throw NumericalError("gmm: " + std::to_string(weights.size()) + " weights for " + std::to_string(t) + " samples");
  if (!weights.allFinite() || weights.minCoeff() < 0.0) throw NumericalError("gmm: weights must be finite and non-negative");
  const double total = weights.sum();
  if (!(total > 0.0)) throw NumericalError("gmm: the weights sum to zero");
  return weights / total;
}

/// [X, X^2]: T x 2D, the samples and their squares side by side, so that each EM step is one
/// matrix product for the log joints and one for the statistics.
/// Writes them into \p out (rows x 2D, e.g. a block of rows of a buffer); \p X may be an expression.
template <class Samples>
void write_with_squares(const Samples& X, Eigen::Ref<Eigen::MatrixXd> out) {
  const Eigen::Index d = X.cols();
  out.leftCols(d) = X;
  out.rightCols(d) = out.leftCols(d).cwiseAbs2();
}

Eigen::MatrixXd with_squares(const Eigen::MatrixXd& X) {
  Eigen::MatrixXd out(X.rows(), 2 * X.cols());
  write_with_squares(X, out);
  return out;
}

/// log(w_k N(x; mu_k, Sigma_k)) = [x, x^2] coefficients + constant: -1/2 sum_d (x^2 - 2 x mu +
/// mu^2) / sigma^2 with the mu^2 part, the weight and the normaliser in the constant.
struct LogJointTerms {
  Eigen::MatrixXd coefficients;  // 2D x K: [mu / sigma^2; -1/2 sigma^2]
  Eigen::RowVectorXd constant;   // K
};

LogJointTerms log_joint_terms(const GaussianMixture& gmm) {
  const Eigen::Index k = gmm.components(), d = gmm.dimensions();
  const Eigen::MatrixXd inverse = gmm.variances.cwiseInverse();  // K x D
  LogJointTerms terms;
  terms.constant.resize(k);
  for (Eigen::Index c = 0; c < k; ++c) {
    const double log_det = (2.0 * M_PI * gmm.variances.row(c).array()).log().sum();
    const double quadratic = (gmm.means.row(c).array().square() * inverse.row(c).array()).sum();
    terms.constant[c] = (gmm.weights[c] > 0.0 ? std::log(gmm.weights[c]) : minus_infinity) - 0.5 * (log_det + quadratic);
  }
  terms.coefficients.resize(2 * d, k);
  terms.coefficients << gmm.means.cwiseProduct(inverse).transpose(), -0.5 * inverse.transpose();
  return terms;
}

/// \throw NumericalError unless \p columns is \p per_dimension columns for each of the mixture's dimensions.
void check_dimensions(const GaussianMixture& gmm, Eigen::Index columns, Eigen::Index per_dimension) {
  if (columns != per_dimension * gmm.dimensions())
    throw NumericalError("gmm: samples have " + std::to_string(columns / per_dimension) + " dimensions, the mixture " +
                         std::to_string(gmm.dimensions()));
}

/// \p out = log(w_k N(x_t; mu_k, Sigma_k)) for the rows of \p XX = [x, x^2] (rows x K).
void write_log_joint(const LogJointTerms& terms, const Eigen::Ref<const Eigen::MatrixXd>& XX,
                     Eigen::Ref<Eigen::MatrixXd> out) {
  out.noalias() = XX * terms.coefficients;
  out.rowwise() += terms.constant;
}

/// T x K log(w_k N(x_t; mu_k, Sigma_k)) from \p XX = with_squares(X).
Eigen::MatrixXd log_joint(const GaussianMixture& gmm, const Eigen::MatrixXd& XX) {
  check_dimensions(gmm, XX.cols(), 2);
  Eigen::MatrixXd out(XX.rows(), gmm.components());
  write_log_joint(log_joint_terms(gmm), XX, out);
  return out;
}

/// Turns log joints into posteriors in place; returns each row's log-sum-exp.
Eigen::VectorXd normalise_rows(Eigen::Ref<Eigen::MatrixXd> log_p) {
  // Column by column (the matrix is column-major: a row's entries are a column apart), each
  // row's sum still taken over its components in order.
  const Eigen::Index rows = log_p.rows();
  const Eigen::VectorXd top = rows > 0 && log_p.cols() > 0 ? Eigen::VectorXd(log_p.rowwise().maxCoeff())
                                                           : Eigen::VectorXd::Constant(rows, minus_infinity);
  for (Eigen::Index t = 0; t < rows; ++t)
    if (!std::isfinite(top[t])) throw NumericalError("gmm: a sample has zero or non-finite likelihood under every component");
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(rows);
  for (Eigen::Index c = 0; c < log_p.cols(); ++c) {
    double* column = log_p.col(c).data();
    for (Eigen::Index t = 0; t < rows; ++t) {
      // exp underflows to exactly 0 below -745.2; libm's underflow path costs several times a
      // normal exp, and most of a sample's components are that far below its best one.
      const double x = column[t] - top[t];
      const double e = x < -746.0 ? 0.0 : std::exp(x);
      column[t] = e;
      sum[t] += e;
    }
  }
  log_p.array().colwise() /= sum.array();
  Eigen::VectorXd lse(rows);
  for (Eigen::Index t = 0; t < rows; ++t) lse[t] = top[t] + std::log(sum[t]);
  return lse;
}

/// Rows per block of the passes below: a block's [x, x^2] and posteriors (128 x 2D and 128 x K)
/// stay in cache between the product that makes the log joints and the one that sums the
/// statistics, where whole-sample temporaries (46 MB for 10k samples of 100 dimensions and K =
/// 38) would stream through memory twice per pass.
constexpr Eigen::Index posterior_block = 128;

/// One pass over the samples in blocks of rows, in order: for each block, \p accumulate(x, xx,
/// g) with x the block's samples, xx = [x, x^2] (a buffer it may overwrite) and g the block's
/// posteriors times the sample weights \p p. Returns sum_t p_t log sum_k w_k N(x_t; mu_k, Sigma_k),
/// the mean log-likelihood.
template <class Accumulate>
double weighted_posterior_blocks(const LogJointTerms& terms, const Eigen::MatrixXd& X, const Eigen::VectorXd& p,
                                 Accumulate&& accumulate) {
  const Eigen::Index t = X.rows();
  const Eigen::Index rows_per_block = std::min(posterior_block, t);
  Eigen::MatrixXd squares(rows_per_block, 2 * X.cols()), posterior(rows_per_block, terms.coefficients.cols());
  double log_likelihood = 0.0;
  for (Eigen::Index start = 0; start < t; start += posterior_block) {
    const Eigen::Index rows = std::min(posterior_block, t - start);
    const auto x = X.middleRows(start, rows);
    auto xx = squares.topRows(rows);
    auto g = posterior.topRows(rows);
    write_with_squares(x, xx);
    write_log_joint(terms, xx, g);
    log_likelihood += normalise_rows(g).dot(p.segment(start, rows));
    g.array().colwise() *= p.segment(start, rows).array();
    accumulate(x, xx, g);
  }
  return log_likelihood;
}

/// The weighted log-likelihood of \p gmm on the samples and, for its M-step (Sanchez et al. 2013,
/// appendix A), each component's posterior mass and the K x 2D statistics [sum p g x, sum p g x^2].
struct ExpectationStep {
  double log_likelihood = 0.0;
  Eigen::VectorXd mass;
  Eigen::MatrixXd statistics;
};

ExpectationStep expectation(const GaussianMixture& gmm, const Eigen::MatrixXd& X, const Eigen::VectorXd& p) {
  ExpectationStep step;
  step.mass = Eigen::VectorXd::Zero(gmm.components());
  step.statistics = Eigen::MatrixXd::Zero(gmm.components(), 2 * X.cols());
  step.log_likelihood = weighted_posterior_blocks(log_joint_terms(gmm), X, p, [&](const auto&, const auto& xx, const auto& g) {
    step.statistics.noalias() += g.transpose() * xx;
    step.mass += g.colwise().sum().transpose();
  });
  return step;
}

/// Seeded k-means++ (Arthur, Vassilvitskii 2007) on weighted samples, then Lloyd iterations:
/// the initial means; the hard assignment gives initial weights and variances.
GaussianMixture kmeans_initialisation(const Eigen::MatrixXd& X, const Eigen::VectorXd& p, Eigen::Index k,
                                      const Eigen::RowVectorXd& floor, std::uint64_t seed) {
  const Eigen::Index t = X.rows(), d = X.cols();
  Rng rng(derive_seed(seed, 0, hash_name("gmm-kmeans++")));
  const auto draw = [&](const Eigen::VectorXd& mass) {
    const double total = mass.sum();
    if (!(total > 0.0)) return static_cast<Eigen::Index>(rng.uniform() * static_cast<double>(t)) % t;
    double u = rng.uniform() * total;
    for (Eigen::Index i = 0; i < t; ++i) {
      u -= mass[i];
      if (u < 0.0) return i;
    }
    for (Eigen::Index i = t - 1; i >= 0; --i)
      if (mass[i] > 0.0) return i;
    return t - 1;
  };
  Eigen::MatrixXd centres(k, d);
  Eigen::VectorXd nearest = Eigen::VectorXd::Constant(t, std::numeric_limits<double>::infinity());
  centres.row(0) = X.row(draw(p));
  for (Eigen::Index c = 0;; ++c) {
    nearest = nearest.cwiseMin((X.rowwise() - centres.row(c)).rowwise().squaredNorm());
    if (c + 1 == k) break;
    centres.row(c + 1) = X.row(draw(p.cwiseProduct(nearest)));
  }
  Eigen::VectorXi label(t);
  for (int iteration = 0; iteration < 10; ++iteration) {
    const Eigen::RowVectorXd centre_norms = centres.rowwise().squaredNorm().transpose();
    const Eigen::MatrixXd distance = (-2.0 * X * centres.transpose()).rowwise() + centre_norms;
    for (Eigen::Index i = 0; i < t; ++i) distance.row(i).minCoeff(&label[i]);
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(k, d);
    Eigen::VectorXd mass = Eigen::VectorXd::Zero(k);
    for (Eigen::Index i = 0; i < t; ++i) {
      sums.row(label[i]) += p[i] * X.row(i);
      mass[label[i]] += p[i];
    }
    for (Eigen::Index c = 0; c < k; ++c)
      if (mass[c] > 0.0) centres.row(c) = sums.row(c) / mass[c];  // an empty cluster keeps its centre
  }
  GaussianMixture gmm;
  gmm.means = centres;
  gmm.weights = Eigen::VectorXd::Zero(k);
  gmm.variances = Eigen::MatrixXd::Zero(k, d);
  for (Eigen::Index i = 0; i < t; ++i) {
    gmm.weights[label[i]] += p[i];
    gmm.variances.row(label[i]) += p[i] * (X.row(i) - centres.row(label[i])).cwiseAbs2();
  }
  for (Eigen::Index c = 0; c < k; ++c) {
    if (gmm.weights[c] > 0.0) gmm.variances.row(c) /= gmm.weights[c];
    gmm.variances.row(c) = gmm.variances.row(c).cwiseMax(floor);
  }
  // Every component starts alive, so that EM can give it samples.
  gmm.weights = gmm.weights.cwiseMax(1e-3 / static_cast<double>(k));
  gmm.weights /= gmm.weights.sum();
  return gmm;
}

}  // namespace

Eigen::MatrixXd gmm_posteriors(const GaussianMixture& gmm, const Eigen::MatrixXd& X) {
  Eigen::MatrixXd posterior = log_joint(gmm, with_squares(X));
  normalise_rows(posterior);
  return posterior;
}

double gmm_mean_log_likelihood(const GaussianMixture& gmm, const Eigen::MatrixXd& X, const Eigen::VectorXd& weights) {
  const Eigen::VectorXd p = normalised_weights(X, weights);
  Eigen::MatrixXd posterior = log_joint(gmm, with_squares(X));
  return normalise_rows(posterior).dot(p);
}

GmmFit fit_gaussian_mixture(const Eigen::MatrixXd& X, const Eigen::VectorXd& weights, const GmmOptions& options) {
  if (options.components < 1) throw NumericalError("gmm: at least one component is needed");
  if (options.max_iterations < 0) throw NumericalError("gmm: max_iterations must not be negative");
  if (!(options.variance_floor > 0.0)) throw NumericalError("gmm: variance_floor must be positive");
  if (!X.allFinite()) throw NumericalError("gmm: the samples contain non-finite values");
  const Eigen::VectorXd p = normalised_weights(X, weights);
  const Eigen::Index d = X.cols();
  const Eigen::Index alive = (p.array() > 0.0).count();
  const Eigen::Index k = std::min<Eigen::Index>(options.components, alive);

  const Eigen::RowVectorXd mean = p.transpose() * X;
  const Eigen::RowVectorXd spread = p.transpose() * (X.rowwise() - mean).cwiseAbs2();
  const double largest = d > 0 ? spread.maxCoeff() : 0.0;
  // Floors: a fraction of the dimension's own variance, and a fraction of the largest one, so
  // that a nearly constant dimension (the HKS at large times) cannot get a standard deviation
  // at the level of numerical noise, which would make encodings hypersensitive to it.
  const Eigen::RowVectorXd floor =
      (1e-3 * spread).cwiseMax(std::max(options.variance_floor * largest, 1e-200));

  GmmFit fit;
  fit.mixture = kmeans_initialisation(X, p, k, floor, options.seed);
  // Each pass gives the current mixture's log-likelihood and the statistics of its M-step.
  ExpectationStep step = expectation(fit.mixture, X, p);
  double current = step.log_likelihood;
  fit.log_likelihood.push_back(current);
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    const auto first = step.statistics.leftCols(d), second = step.statistics.rightCols(d);
    for (Eigen::Index c = 0; c < k; ++c) {
      fit.mixture.weights[c] = step.mass[c];
      if (!(step.mass[c] > 1e-300)) continue;  // no samples: the component is dead, its parameters unused
      fit.mixture.means.row(c) = first.row(c) / step.mass[c];
      const Eigen::RowVectorXd variance = second.row(c) / step.mass[c] - fit.mixture.means.row(c).cwiseAbs2();
      fit.mixture.variances.row(c) = variance.cwiseMax(floor);
    }
    fit.mixture.weights /= fit.mixture.weights.sum();
    step = expectation(fit.mixture, X, p);
    const double next = step.log_likelihood;
    fit.log_likelihood.push_back(next);
    fit.iterations = iteration;
    if (next - current < options.tolerance) {
      fit.converged = true;
      break;
    }
    current = next;
  }
  return fit;
}

PosteriorMoments posterior_moments(const GaussianMixture& gmm, const Eigen::MatrixXd& X, const Eigen::VectorXd& weights) {
  check_dimensions(gmm, X.cols(), 1);
  const Eigen::VectorXd p = normalised_weights(X, weights);
  const Eigen::Index d = X.cols(), k = gmm.components();
  const Eigen::RowVectorXd m = p.transpose() * X;
  Eigen::MatrixXd statistics = Eigen::MatrixXd::Zero(k, 2 * d);  // K x 2D
  PosteriorMoments out;
  out.s0 = Eigen::VectorXd::Zero(k);
  weighted_posterior_blocks(log_joint_terms(gmm), X, p, [&](const auto& x, auto& xx, const auto& g) {
    write_with_squares(x.rowwise() - m, xx);
    statistics.noalias() += g.transpose() * xx;
    out.s0 += g.colwise().sum().transpose();
  });
  out.s1 = statistics.leftCols(d);
  out.s2 = statistics.rightCols(d);
  out.centred_means = gmm.means.rowwise() - m;
  return out;
}

Eigen::VectorXd fisher_vector(const GaussianMixture& gmm, const Eigen::MatrixXd& X, const Eigen::VectorXd& weights,
                              bool improved) {
  return fisher_vector(gmm, posterior_moments(gmm, X, weights), improved);
}

Eigen::VectorXd fisher_vector(const GaussianMixture& gmm, const PosteriorMoments& moments, bool improved) {
  const Eigen::Index k = gmm.components(), d = gmm.dimensions();
  Eigen::VectorXd fv = Eigen::VectorXd::Zero(2 * d * k);
  for (Eigen::Index c = 0; c < k; ++c) {
    if (!(gmm.weights[c] > 0.0)) continue;
    const Eigen::ArrayXd mu = moments.centred_means.row(c).transpose().array();
    const Eigen::ArrayXd variance = gmm.variances.row(c).transpose().array();
    const Eigen::ArrayXd first = moments.s1.row(c).transpose().array(), second = moments.s2.row(c).transpose().array();
    const double s0 = moments.s0[c];
    // sum_t p gamma (x - mu) / sigma and sum_t p gamma [((x - mu) / sigma)^2 - 1].
    fv.segment(c * d, d) = ((first - s0 * mu) / variance.sqrt()).matrix() / std::sqrt(gmm.weights[c]);
    fv.segment((k + c) * d, d) =
        ((second - 2.0 * mu * first + s0 * mu.square()) / variance - s0).matrix() / std::sqrt(2.0 * gmm.weights[c]);
  }
  if (improved) {
    fv = fv.unaryExpr([](double z) { return std::copysign(std::sqrt(std::abs(z)), z); });
    const double norm = fv.norm();
    if (norm > 0.0) fv /= norm;
  }
  return fv;
}

Eigen::VectorXd super_vector(const GaussianMixture& gmm, const Eigen::MatrixXd& X, const Eigen::VectorXd& weights,
                             double s, bool normalize) {
  return super_vector(gmm, posterior_moments(gmm, X, weights), s, normalize);
}

Eigen::VectorXd super_vector(const GaussianMixture& gmm, const PosteriorMoments& moments, double s, bool normalize) {
  const Eigen::Index k = gmm.components(), d = gmm.dimensions();
  Eigen::VectorXd sv = Eigen::VectorXd::Zero(k * (d + 1));
  for (Eigen::Index c = 0; c < k; ++c) {
    const double mass = moments.s0[c];
    if (!(mass > 0.0)) continue;
    sv[c * (d + 1)] = s * std::sqrt(mass);
    sv.segment(c * (d + 1) + 1, d) =
        (moments.s1.row(c) - mass * moments.centred_means.row(c)).transpose() / std::sqrt(mass);
  }
  if (normalize) {
    const double norm = sv.norm();
    if (norm > 0.0) sv /= norm;
  }
  return sv;
}

}  // namespace seqsim
