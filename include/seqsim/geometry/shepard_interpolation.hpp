#pragma once
/// \file
/// Shepard (inverse-distance) interpolation of values at scattered points: Shepard, "A
/// two-dimensional interpolation function for irregularly-spaced data", ACM 1968; the template
/// paper, section 6.2: f(p) = sum_i w_i(p) f(p_i) / sum_i w_i(p), w_i(p) = |p - p_i|^-alpha.
/// Zeroth-order precision: constants are reproduced exactly.

#include <Eigen/Core>

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

/// Shepard interpolants of the columns of \p values (given at \p samples) at \p points.
/// A point within 1e-12 (relative to the sample cloud's extent) of a sample takes that sample's
/// value. \param samples #S x 3; \param values #S x k; \param points #P x 3; \param alpha > 0
/// (paper: 1, 2, 3). \return #P x k. Cost O(#P #S), parallel over points.
/// \throw NumericalError when there are no samples or the sizes disagree.
Eigen::MatrixXd shepard_interpolate(const Vertices& samples, const Eigen::MatrixXd& values, const Vertices& points,
                                    double alpha);

}  // namespace seqsim
