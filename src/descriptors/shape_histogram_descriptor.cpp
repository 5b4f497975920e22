#include "seqsim/descriptors/shape_histogram_descriptor.hpp"

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/descriptors/sampled_histogram.hpp"
#include "seqsim/geometry/surface_sampler.hpp"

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

/// SHss: each sample binned as it is drawn (sampled_histogram), no point set kept.
Eigen::VectorXd surface_shell_histogram(const FrameContext& frame, const ShapeHistogramParameters& p,
                                        std::uint64_t stream) {
  if (!(frame.total_area() > 0.0)) throw NumericalError("surface-shell: the surface has zero area");
  const SurfaceSampler sampler(frame.mesh(), frame.face_areas());
  const Eigen::Vector3d centre = frame.surface_centroid();
  const double outer = p.bins.radius * frame.reference_length();
  return sampled_histogram(p.samples, p.bins.shells, frame.seed(), stream, [&](Rng& rng) {
    return clamped_bin((sampler.sample(rng) - centre).norm(), outer, p.bins.shells);
  });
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
  const std::uint64_t stream = hash_name(name());
  if (sampling_ == HistogramSampling::surface && partition_ == HistogramPartition::shells)
    return surface_shell_histogram(frame, params_, stream);
  const WeightedPoints points = sampling_ == HistogramSampling::surface ? surface_points(frame, params_.samples, stream)
                                                                        : volume_points(frame, params_.volume);
  switch (partition_) {
    case HistogramPartition::shells: return shell_histogram(points, params_.bins.radius * length, params_.bins.shells);
    case HistogramPartition::spherical_pca:
      return spherical_histogram(points, principal_axes(points), spherical_grid(params_.bins, length));
    case HistogramPartition::spherical_rotation:
      return rotation_histogram_vector(points, params_.bins, params_.search, length, frame.reference().up_axis);
  }
  return {};
}

double ShapeHistogram::distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
  if (partition_ == HistogramPartition::spherical_rotation)
    return rotation_histogram_distance(a, b, params_.bins, params_.search, metric());
  return Descriptor::distance(a, b);
}

}  // namespace seqsim
