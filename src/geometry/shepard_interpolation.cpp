#include "seqsim/geometry/shepard_interpolation.hpp"

#include <tbb/parallel_for.h>

#include <cmath>

#include "seqsim/core/error.hpp"

namespace seqsim {

Eigen::MatrixXd shepard_interpolate(const Vertices& samples, const Eigen::MatrixXd& values, const Vertices& points,
                                    double alpha) {
  if (samples.rows() == 0) throw NumericalError("Shepard interpolation: no samples");
  if (values.rows() != samples.rows()) throw NumericalError("Shepard interpolation: values and samples differ in count");
  if (!(alpha > 0.0)) throw NumericalError("Shepard interpolation: alpha must be positive");
  const Eigen::Vector3d lo = samples.colwise().minCoeff().transpose(), hi = samples.colwise().maxCoeff().transpose();
  const double coincident = 1e-12 * std::max((hi - lo).norm(), 1e-300);
  Eigen::MatrixXd out(points.rows(), values.cols());
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, points.rows(), 16), [&](const tbb::blocked_range<Eigen::Index>& r) {
    for (Eigen::Index q = r.begin(); q != r.end(); ++q) {
      const Eigen::RowVector3d x = points.row(q);
      Eigen::RowVectorXd total = Eigen::RowVectorXd::Zero(values.cols());
      double total_weight = 0.0;
      Eigen::Index at_sample = -1;
      for (Eigen::Index i = 0; i < samples.rows(); ++i) {
        const double squared = (samples.row(i) - x).squaredNorm();
        if (squared <= coincident * coincident) {
          at_sample = i;
          break;
        }
        // |p - p_i|^-alpha = (|p - p_i|^2)^(-alpha / 2); alpha = 2 needs no pow.
        const double w = alpha == 2.0 ? 1.0 / squared : std::pow(squared, -0.5 * alpha);
        total += w * values.row(i);
        total_weight += w;
      }
      out.row(q) = at_sample >= 0 ? Eigen::RowVectorXd(values.row(at_sample)) : Eigen::RowVectorXd(total / total_weight);
    }
  });
  return out;
}

}  // namespace seqsim
