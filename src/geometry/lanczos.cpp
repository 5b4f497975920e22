#include "seqsim/geometry/lanczos.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

#include "seqsim/core/random.hpp"

namespace seqsim {

bool tridiagonal_eigenvalues_and_last_components(const Eigen::VectorXd& diagonal, const Eigen::VectorXd& off_diagonal,
                                                 Eigen::VectorXd& values, Eigen::VectorXd& last_components) {
  const Eigen::Index m = diagonal.size();
  values = diagonal;
  last_components = Eigen::VectorXd::Zero(m);
  if (m == 0) return true;
  last_components[m - 1] = 1.0;  // the last row of the identity, rotated as the eigenvectors are
  Eigen::VectorXd e = Eigen::VectorXd::Zero(m);
  e.head(m - 1) = off_diagonal.head(m - 1);
  double* d = values.data();
  double* z = last_components.data();
  const double eps = std::numeric_limits<double>::epsilon();
  // sqrt(a^2 + b^2) without hypot's care for overflow, which costs several times as much: the
  // entries of a Lanczos matrix are far from 1e154 (an underflow to 0 takes the split below).
  const auto norm2 = [](double a, double b) { return std::sqrt(a * a + b * b); };
  // Implicit QL with Wilkinson shifts (tqli of Numerical Recipes, the rotations kept for one row).
  for (Eigen::Index l = 0; l < m; ++l) {
    int sweeps = 0;
    Eigen::Index k = l;
    do {
      for (k = l; k < m - 1; ++k)  // the first negligible off-diagonal entry at or after l
        if (std::abs(e[k]) <= eps * (std::abs(d[k]) + std::abs(d[k + 1]))) break;
      if (k == l) break;
      if (sweeps++ == 30) return false;
      double g = (d[l + 1] - d[l]) / (2.0 * e[l]);
      double r = norm2(g, 1.0);
      g = d[k] - d[l] + e[l] / (g + std::copysign(r, g));
      double s = 1.0, c = 1.0, p = 0.0;
      Eigen::Index i = k - 1;
      for (; i >= l; --i) {
        double f = s * e[i];
        const double b = c * e[i];
        e[i + 1] = r = norm2(f, g);
        if (r == 0.0) {  // underflow: split the matrix here and start the sweep again
          d[i + 1] -= p;
          e[k] = 0.0;
          break;
        }
        s = f / r;
        c = g / r;
        g = d[i + 1] - p;
        r = (d[i] - g) * s + 2.0 * c * b;
        p = s * r;
        d[i + 1] = g + p;
        g = c * r - b;
        f = z[i + 1];
        z[i + 1] = s * z[i] + c * f;
        z[i] = c * z[i] - s * f;
      }
      if (r == 0.0 && i >= l) continue;
      d[l] -= p;
      e[l] = g;
      e[k] = 0.0;
    } while (k != l);
  }
  return true;
}

namespace {

/// Largest |X^T diag(b) X - I| of the Ritz vectors accepted: semi-orthogonality leaves about
/// sqrt(eps) (1.5e-8; 2.5e-8 measured on a torus), a ghost copy about 1.
constexpr double max_gram_error = 1e-5;

/// The indices of the \p count largest of \p values, or of -1/value with \p by_inverse, largest
/// first (ties by index).
std::vector<Eigen::Index> largest(const Eigen::VectorXd& values, Eigen::Index count, bool by_inverse) {
  std::vector<Eigen::Index> order(static_cast<std::size_t>(values.size()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  const auto key = [&](Eigen::Index i) { return by_inverse ? -1.0 / values[i] : values[i]; };
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return key(a) > key(b); });
  order.resize(static_cast<std::size_t>(count));
  return order;
}

}  // namespace

LanczosResult lanczos_largest(const LinearOperator& apply, const Eigen::VectorXd& b, const LanczosOptions& options) {
  const Eigen::Index n = b.size();
  const Eigen::Index wanted = options.wanted;
  LanczosResult result;
  const Eigen::Index max_steps = std::min(n, options.max_steps > 0 ? options.max_steps : 3 * wanted + 16);
  if (wanted < 1 || wanted >= n || max_steps < wanted) return result;
  const Eigen::Index first_check = std::min(max_steps, options.first_check > 0 ? options.first_check : 2 * wanted + 1);
  const Eigen::Index interval = std::max<Eigen::Index>(1, options.check_interval);
  const double eps = std::numeric_limits<double>::epsilon();
  const double semi_orthogonal = std::sqrt(eps);
  const double eps23 = std::pow(eps, 2.0 / 3.0);
  // The rounding level of a new vector against its predecessor, and the factor of the rounding
  // term of Simon's recurrence (deterministic and on the large side: an estimate that is too
  // large costs a reorthogonalisation, one too small a spurious eigenvalue).
  const double local_noise = eps * std::sqrt(static_cast<double>(n));
  constexpr double rounding_factor = 3.0;

  const auto inner = [&](const Eigen::VectorXd& x, const auto& y) { return x.dot(b.cwiseProduct(y)); };
  Eigen::MatrixXd V(n, max_steps + 1);  // Lanczos vectors; columns touched as the iteration reaches them
  Eigen::VectorXd alpha(max_steps), beta(max_steps), w(n), bw(n), h(max_steps + 1);
  // Rows j - 1, j and j + 1 of Simon's estimates omega(j, k) of <v_j, v_k>.
  Eigen::VectorXd omega_previous = Eigen::VectorXd::Zero(max_steps + 2), omega = omega_previous,
                  omega_next = omega_previous;
  Rng rng(options.seed);
  for (Eigen::Index i = 0; i < n; ++i) V(i, 0) = rng.uniform() - 0.5;
  V.col(0) /= std::sqrt(inner(V.col(0), V.col(0)));
  omega[0] = 1.0;
  bool reorthogonalize_next = false;
  std::vector<std::pair<Eigen::Index, Eigen::Index>> intervals;  // [first, last) of the vectors reorthogonalised against
  double norm_estimate = 0.0;  // of T, for the breakdown test
  Eigen::VectorXd values, last;
  for (Eigen::Index j = 0; j < max_steps; ++j) {
    apply(V.col(j).data(), w.data());
    ++result.steps;
    if (j > 0) w -= beta[j - 1] * V.col(j - 1);
    double a = inner(w, V.col(j));
    w -= a * V.col(j);
    const double correction = inner(w, V.col(j));  // local orthogonality, which the recurrence assumes
    w -= correction * V.col(j);
    a += correction;
    alpha[j] = a;
    double norm = std::sqrt(inner(w, w));

    // omega(j + 1, k) by Simon's recurrence, from beta_j v_{j+1} = A v_j - alpha_j v_j - beta_{j-1} v_{j-1}.
    // Its rounding term scales with beta_k + beta_j; by_inverse (an indefinite operator, whose
    // largest |theta| can be far above the betas) with the estimate of ||T|| instead, as in
    // Simon's analysis: with beta_k + beta_j, 10 of 118 solves of crane frames from inside the
    // spectrum did not converge in 2 k + 16 steps or returned a ghost, with ||T|| none did.
    const auto rounding_scale = [&](Eigen::Index k) {
      return options.by_inverse ? std::max(norm_estimate, beta[k] + norm) : beta[k] + norm;
    };
    double worst = 0.0;
    for (Eigen::Index k = 0; k + 1 <= j; ++k) {
      double t = beta[k] * omega[k + 1] + (alpha[k] - a) * omega[k] - beta[j - 1] * omega_previous[k];
      if (k > 0) t += beta[k - 1] * omega[k - 1];
      t += std::copysign(rounding_factor * eps * rounding_scale(k), t);
      omega_next[k] = norm > 0.0 ? t / norm : std::numeric_limits<double>::infinity();
      worst = std::max(worst, std::abs(omega_next[k]));
    }
    omega_next[j] = local_noise;
    omega_next[j + 1] = 1.0;
    if (reorthogonalize_next || worst > semi_orthogonal) {
      if (!reorthogonalize_next) {
        // The vectors to orthogonalise against: every earlier one, or (selective) the runs of
        // consecutive ones whose estimate passes eta around those that passed sqrt(eps)
        // (Larsen's modified partial reorthogonalisation, PROPACK); the next vector takes the same.
        intervals.clear();
        if (!options.selective) {
          intervals.emplace_back(0, j + 1);
        } else {
          const double eta = std::pow(eps, 0.75);
          for (Eigen::Index k = 0; k <= j; ++k) {
            if (!(std::abs(omega_next[k]) > semi_orthogonal)) continue;
            Eigen::Index first = k, last = k + 1;
            while (first > 0 && std::abs(omega_next[first - 1]) > eta) --first;
            while (last <= j && std::abs(omega_next[last]) > eta) ++last;
            if (!intervals.empty() && first <= intervals.back().second)
              intervals.back().second = std::max(intervals.back().second, last);
            else
              intervals.emplace_back(first, last);
            k = last - 1;
          }
        }
      } else if (!intervals.empty()) {
        intervals.back().second = std::max(intervals.back().second, j + 1);  // and the vector just made
      }
      // Classical Gram-Schmidt against them, once more when it cancels most of w.
      for (int pass = 0; pass < 2; ++pass) {
        bw = b.cwiseProduct(w);
        for (const auto& [first, last] : intervals) {
          const auto block = V.middleCols(first, last - first);
          h.head(last - first).noalias() = block.transpose() * bw;
          w.noalias() -= block * h.head(last - first);
          result.reorthogonalized_columns += last - first;
        }
        const double before = norm;
        norm = std::sqrt(inner(w, w));
        if (norm > 0.7071 * before) break;
      }
      ++result.reorthogonalizations;
      for (const auto& [first, last] : intervals) omega_next.segment(first, last - first).setConstant(local_noise);
      reorthogonalize_next = !reorthogonalize_next;  // the next vector too: both rows are then reset
    }
    norm_estimate = std::max(norm_estimate, std::abs(a) + norm + (j > 0 ? beta[j - 1] : 0.0));
    beta[j] = norm;
    if (!(norm > 1e3 * eps * norm_estimate)) return result;  // an invariant subspace: too few pairs
    V.col(j + 1) = w / norm;
    std::swap(omega_previous, omega);
    std::swap(omega, omega_next);

    const Eigen::Index m = j + 1;
    if (m < first_check || ((m - first_check) % interval != 0 && m != max_steps)) continue;
    // Converged when every wanted Ritz pair's residual |beta_m s_mi| is below the tolerance.
    const auto converged = [&](const Eigen::VectorXd& theta, const auto& last_row, const std::vector<Eigen::Index>& idx) {
      for (const Eigen::Index i : idx)
        if (!(std::abs(norm * last_row[i]) < options.tolerance * std::max(std::abs(theta[i]), eps23))) return false;
      return true;
    };
    if (!tridiagonal_eigenvalues_and_last_components(alpha.head(m), beta.head(m - 1), values, last)) continue;
    if (!converged(values, last, largest(values, wanted, options.by_inverse))) continue;
    // The Ritz vectors from the whole eigendecomposition of T, tested again with its vectors.
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> T;
    T.computeFromTridiagonal(alpha.head(m), beta.head(m - 1), Eigen::ComputeEigenvectors);
    if (T.info() != Eigen::Success) continue;
    const std::vector<Eigen::Index> top = largest(T.eigenvalues(), wanted, options.by_inverse);
    const Eigen::VectorXd last_row = T.eigenvectors().row(m - 1).transpose();
    if (!converged(T.eigenvalues(), last_row, top)) continue;
    Eigen::MatrixXd S(m, wanted);
    result.values.resize(wanted);
    for (Eigen::Index i = 0; i < wanted; ++i) {
      S.col(i) = T.eigenvectors().col(top[static_cast<std::size_t>(i)]);
      result.values[i] = T.eigenvalues()[top[static_cast<std::size_t>(i)]];
    }
    result.vectors.noalias() = V.leftCols(m) * S;
    // Semi-orthogonal Lanczos vectors give Ritz vectors orthonormal only to about sqrt(eps) (2.5e-8
    // on a torus whose inner product has entries of 1e-8 relative): one Cholesky QR step in the
    // inner product, X <- X L^-T with L L^T = X^T diag(b) X, makes them orthonormal to rounding.
    const Eigen::MatrixXd gram = result.vectors.transpose() * b.asDiagonal() * result.vectors;
    // Far from orthonormal: two Ritz vectors are copies of one eigenvector (a ghost, which
    // semi-orthogonality should prevent but a shift inside the spectrum was seen to produce),
    // standing in for an eigenpair the iteration missed. Not converged.
    if (!((gram - Eigen::MatrixXd::Identity(wanted, wanted)).cwiseAbs().maxCoeff() <= max_gram_error)) {
      result.values.resize(0);
      result.vectors.resize(0, 0);
      return result;
    }
    const Eigen::LLT<Eigen::MatrixXd> cholesky(gram);
    if (cholesky.info() == Eigen::Success) cholesky.matrixU().solveInPlace<Eigen::OnTheRight>(result.vectors);
    result.converged = true;
    return result;
  }
  return result;
}

}  // namespace seqsim
