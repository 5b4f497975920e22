#include "seqsim/descriptors/shape_histogram_descriptor.hpp"

#include <cmath>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"

namespace seqsim {
namespace {

std::string histogram_name(HistogramSampling sampling, HistogramPartition partition) {
  const std::string prefix = sampling == HistogramSampling::surface ? "surface-" : "volume-";
  switch (partition) {
    case HistogramPartition::shells: return prefix + "shell";
    case HistogramPartition::spherical_pca: return prefix + "spherical-pca";
    case HistogramPartition::spherical_rotation: return prefix + "spherical-rotation";
  }
  return prefix;
}

}  // namespace

ShapeHistogram::ShapeHistogram(HistogramSampling sampling, HistogramPartition partition,
                               ShapeHistogramParameters params)
    : DescriptorWithParameters(std::move(params), Metric::L2),
      sampling_(sampling),
      partition_(partition),
      name_(histogram_name(sampling, partition)) {
  check(params_);
}

std::string_view ShapeHistogram::summary() const {
  const bool surface = sampling_ == HistogramSampling::surface;
  switch (partition_) {
    case HistogramPartition::shells:
      return surface ? "fraction of surface area in concentric shells about the centre of mass (SHss)"
                     : "fraction of the interior volume in concentric shells about the centre of mass (SHvs)";
    case HistogramPartition::spherical_pca:
      return surface ? "spherical-coordinate histogram of surface area in the principal axes (SHsp)"
                     : "spherical-coordinate histogram of the interior volume in the principal axes (SHvp)";
    case HistogramPartition::spherical_rotation:
      return surface
                 ? "spherical-coordinate histogram of surface area, compared up to rotation about the up axis (SHsr)"
                 : "spherical-coordinate histogram of the interior volume, compared up to rotation about the up axis "
                   "(SHvr)";
  }
  return "";
}

std::string_view ShapeHistogram::citation() const { return shape_histogram_citation; }

Invariance ShapeHistogram::invariance() const {
  Invariance claimed = Invariance::similarity();
  if (partition_ == HistogramPartition::spherical_rotation) claimed.rotation = Invariance::Rotation::about_up_axis;
  return claimed;
}

void ShapeHistogram::declare(ParameterList& list, ShapeHistogramParameters& p) const {
  describe(list, p.bins, partition_ != HistogramPartition::shells);
  if (sampling_ == HistogramSampling::surface)
    list.integer("samples", p.samples, Range::at_least(1), surface_samples_parameter_doc);
  else
    describe(list, p.volume);
  if (partition_ == HistogramPartition::spherical_rotation) describe(list, p.search);
}

void ShapeHistogram::check(const ShapeHistogramParameters& p) const {
  if (partition_ == HistogramPartition::spherical_rotation) validate(p.bins, p.search);
}

Eigen::VectorXd ShapeHistogram::compute(const FrameContext& frame) const {
  const double length = frame.reference_length();
  const bool surface = sampling_ == HistogramSampling::surface;
  WeightedPoints volume;
  if (!surface) volume = volume_points(frame, params_.volume);
  const WeightedPoints& points = surface ? shared_surface_points(frame, params_.samples) : volume;
  switch (partition_) {
    case HistogramPartition::shells: return shell_histogram(points, params_.bins.radius * length, params_.bins.shells);
    case HistogramPartition::spherical_pca:
      return spherical_histogram(points, surface ? shared_surface_axes(frame, params_.samples) : principal_axes(points),
                                 spherical_grid(params_.bins, length));
    case HistogramPartition::spherical_rotation:
      return rotation_histogram_vector(points, params_.bins, params_.search, length, frame.reference().up_axis);
  }
  return {};
}

double ShapeHistogram::distance(ConstVectorRef a, ConstVectorRef b) const {
  if (partition_ == HistogramPartition::spherical_rotation)
    return rotation_histogram_distance(a, b, params_.bins, params_.search, metric());
  return Descriptor::distance(a, b);
}

void ShapeHistogram::distances(const std::vector<ConstVectorRef>& a, const std::vector<ConstVectorRef>& b,
                               double* out) const {
  if (partition_ == HistogramPartition::spherical_rotation)
    return rotation_histogram_distances(a, b, params_.bins, params_.search, metric(), out);
  Descriptor::distances(a, b, out);
}

bool ShapeHistogram::has_distance_bound() const {
  return partition_ == HistogramPartition::spherical_rotation && metric() == Metric::L2;
}

Eigen::VectorXd ShapeHistogram::distance_bound_key(ConstVectorRef vector) const {
  if (!has_distance_bound()) return Descriptor::distance_bound_key(vector);
  return rotation_histogram_bound_key(vector, params_.bins, params_.search);
}

Eigen::VectorXd ShapeHistogram::neighbor_proxy(ConstVectorRef vector) const {
  if (partition_ != HistogramPartition::spherical_rotation) return Descriptor::neighbor_proxy(vector);
  // The coarse histogram (rings x M, ring-major, at the start of the vector): per ring the
  // magnitudes |DFT_M[k]|, k = 0 .. M/2, times sqrt(w_k / M) (w_k = 2 but for k = 0 and M/2).
  // A turn by whole coarse bins leaves them as they are, and by Parseval and the triangle
  // inequality their L2 distance is at most that of the coarse histograms at any such turn (the
  // search's finer turns can come closer: a ranking proxy, not a bound).
  const RotationHistogramLayout layout = rotation_layout(params_.bins, params_.search);
  const int M = layout.coarse_bins, half = M / 2 + 1;
  Eigen::VectorXd proxy(static_cast<Eigen::Index>(layout.rings) * half);
  for (int r = 0; r < layout.rings; ++r) {
    const double* ring = vector.data() + static_cast<Eigen::Index>(r) * M;
    for (int k = 0; k < half; ++k) {
      double re = 0.0, im = 0.0;
      for (int m = 0; m < M; ++m) {
        const double angle = -2.0 * 3.14159265358979323846 * k * m / M;
        re += ring[m] * std::cos(angle);
        im += ring[m] * std::sin(angle);
      }
      const double w = (k == 0 || 2 * k == M) ? 1.0 : 2.0;
      proxy(static_cast<Eigen::Index>(r) * half + k) = std::sqrt(w / M) * std::hypot(re, im);
    }
  }
  return proxy;
}

double ShapeHistogram::distance_lower_bound(ConstVectorRef key_a, ConstVectorRef key_b) const {
  if (!has_distance_bound()) return Descriptor::distance_lower_bound(key_a, key_b);
  return rotation_histogram_lower_bound(key_a, key_b, params_.bins, params_.search);
}

}  // namespace seqsim
