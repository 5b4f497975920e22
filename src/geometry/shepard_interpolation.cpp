#include "seqsim/geometry/shepard_interpolation.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "seqsim/core/error.hpp"

namespace seqsim {
namespace {

constexpr int lanes = 8;
typedef double Lanes __attribute__((vector_size(lanes * sizeof(double))));

/// The interpolant at points(q) one point at a time: w_i = |p - p_i|^-alpha, and a point on a
/// sample takes its value.
Eigen::RowVectorXd interpolate_at(const Vertices& samples, const Eigen::MatrixXd& values, const Eigen::RowVector3d& x,
                                  double alpha, double coincident) {
  Eigen::RowVectorXd total = Eigen::RowVectorXd::Zero(values.cols());
  double total_weight = 0.0;
  for (Eigen::Index i = 0; i < samples.rows(); ++i) {
    const double dx = samples(i, 0) - x[0], dy = samples(i, 1) - x[1], dz = samples(i, 2) - x[2];
    const double squared = dx * dx + dy * dy + dz * dz;
    if (squared <= coincident * coincident) return values.row(i);
    // |p - p_i|^-alpha = (|p - p_i|^2)^(-alpha / 2); alpha = 2 needs no pow.
    const double w = alpha == 2.0 ? 1.0 / squared : std::pow(squared, -0.5 * alpha);
    total += w * values.row(i);
    total_weight += w;
  }
  return total / total_weight;
}

/// The same for one value column and alpha = 2 at up to eight points at once, one lane a point:
/// each lane sums over the samples in the same order with the same operations, so its result is
/// interpolate_at's bit for bit (this file is compiled without fused multiply-adds, which a
/// compiler would form differently in the two loops). A lane cannot stop at a coincident sample;
/// its smallest squared distance is kept, and a lane that met one is done again by interpolate_at.
void inverse_square_lanes(const Vertices& samples, const Eigen::MatrixXd& values, const Vertices& points,
                          Eigen::Index first, Eigen::Index count, double coincident, Eigen::MatrixXd& out) {
  Lanes px, py, pz;
  for (int l = 0; l < lanes; ++l) {
    const Eigen::Index q = first + std::min<Eigen::Index>(l, count - 1);
    px[l] = points(q, 0), py[l] = points(q, 1), pz[l] = points(q, 2);
  }
  Lanes total = {}, weight = {}, nearest = {};
  nearest += std::numeric_limits<double>::infinity();
  const double* v = values.data();
  for (Eigen::Index i = 0; i < samples.rows(); ++i) {
    const Lanes dx = samples(i, 0) - px, dy = samples(i, 1) - py, dz = samples(i, 2) - pz;
    const Lanes squared = dx * dx + dy * dy + dz * dz;
    const Lanes w = 1.0 / squared;
    total += w * v[i];
    weight += w;
    nearest = squared < nearest ? squared : nearest;
  }
  for (int l = 0; l < count; ++l) {
    const Eigen::Index q = first + l;
    out(q, 0) = nearest[l] <= coincident * coincident ? interpolate_at(samples, values, points.row(q), 2.0, coincident)[0]
                                                      : total[l] / weight[l];
  }
}

}  // namespace

Eigen::MatrixXd shepard_interpolate(const Vertices& samples, const Eigen::MatrixXd& values, const Vertices& points,
                                    double alpha) {
  if (samples.rows() == 0) throw NumericalError("Shepard interpolation: no samples");
  if (values.rows() != samples.rows()) throw NumericalError("Shepard interpolation: values and samples differ in count");
  if (!(alpha > 0.0)) throw NumericalError("Shepard interpolation: alpha must be positive");
  const Eigen::Vector3d lo = samples.colwise().minCoeff().transpose(), hi = samples.colwise().maxCoeff().transpose();
  const double coincident = 1e-12 * std::max((hi - lo).norm(), 1e-300);
  Eigen::MatrixXd out(points.rows(), values.cols());
  if (alpha == 2.0 && values.cols() == 1) {  // the template descriptors' case
    const Eigen::Index blocks = (points.rows() + lanes - 1) / lanes;
    tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, blocks, 2), [&](const tbb::blocked_range<Eigen::Index>& r) {
      for (Eigen::Index b = r.begin(); b != r.end(); ++b)
        inverse_square_lanes(samples, values, points, b * lanes, std::min<Eigen::Index>(lanes, points.rows() - b * lanes),
                             coincident, out);
    });
    return out;
  }
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, points.rows(), 16), [&](const tbb::blocked_range<Eigen::Index>& r) {
    for (Eigen::Index q = r.begin(); q != r.end(); ++q)
      out.row(q) = interpolate_at(samples, values, points.row(q), alpha, coincident);
  });
  return out;
}

}  // namespace seqsim
