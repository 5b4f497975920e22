#include "seqsim/descriptors/spin_image.hpp"

#include <algorithm>
#include <cmath>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/descriptors/sampled_histogram.hpp"
#include "seqsim/descriptors/shape_histogram.hpp"

namespace seqsim {

void describe(ParameterList& list, SpinImageParameters& p) {
  list.integer("bins", p.bins, Range::between(1, 4096),
               "bins per coordinate, Nb = Nb_alpha = Nb_beta (temporal-sequence paper 5.1.2: 40)");
  list.real("radius", p.radius, Range::positive(),
            "support in units of L = run length unit: alpha in [-radius L, radius L], beta in [0, radius L]");
  list.integer("samples", p.samples, Range::at_least(1), surface_samples_parameter_doc);
}

SpinImage::SpinImage(SpinImageParameters params) : DescriptorWithParameters(params, Metric::L2) {}

std::string_view SpinImage::summary() const {
  return "histogram of surface points by distance along and from the first principal axis (global spin image)";
}

std::string_view SpinImage::citation() const {
  return "Johnson, Hebert, spin images, IEEE PAMI 1999; Huang, Hilton, Starck, IJCV 2010, 3.2";
}

Eigen::VectorXd SpinImage::compute(const FrameContext& frame) const {
  const WeightedPoints& points = shared_surface_points(frame, params_.samples);
  const Eigen::Vector3d axis = shared_surface_axes(frame, params_.samples).row(2).transpose();
  const double support = params_.radius * frame.reference_length();
  const int n = params_.bins;
  Eigen::VectorXd histogram = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n) * n);
  for (Eigen::Index i = 0; i < points.points.rows(); ++i) {
    const Eigen::Vector3d d = points.points.row(i).transpose() - points.centre;
    const double alpha = d.dot(axis);
    const double beta = (d - alpha * axis).norm();
    const int row = clamped_bin(alpha + support, 2.0 * support, n);
    const int column = clamped_bin(beta, support, n);
    histogram[static_cast<Eigen::Index>(row) * n + column] += points.weights[i];
  }
  return histogram / histogram.sum();
}

}  // namespace seqsim
