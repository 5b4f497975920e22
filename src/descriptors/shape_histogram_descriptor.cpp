#include "seqsim/descriptors/shape_histogram_descriptor.hpp"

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

bool ShapeHistogram::has_distance_bound() const {
  return partition_ == HistogramPartition::spherical_rotation && metric() == Metric::L2;
}

Eigen::VectorXd ShapeHistogram::distance_bound_key(ConstVectorRef vector) const {
  if (!has_distance_bound()) return Descriptor::distance_bound_key(vector);
  return rotation_histogram_bound_key(vector, params_.bins, params_.search);
}

double ShapeHistogram::distance_lower_bound(ConstVectorRef key_a, ConstVectorRef key_b) const {
  if (!has_distance_bound()) return Descriptor::distance_lower_bound(key_a, key_b);
  return rotation_histogram_lower_bound(key_a, key_b, params_.bins, params_.search);
}

}  // namespace seqsim
