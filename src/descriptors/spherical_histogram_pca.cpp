#include "seqsim/descriptors/spherical_histogram_pca.hpp"

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"

namespace seqsim {

Eigen::VectorXd pca_spherical_histogram(const WeightedPoints& points, const SphericalBinParameters& bins,
                                        double length) {
  return spherical_histogram(points, principal_axes(points), spherical_grid(bins, length));
}

std::vector<ParameterField> describe(SurfaceSphericalPcaParameters& p) {
  std::vector<ParameterField> fields;
  describe_spherical_bins(p.bins, fields);
  fields.push_back({"samples", &p.samples, surface_samples_parameter_doc});
  return fields;
}

void validate(const SurfaceSphericalPcaParameters& p) {
  validate_spherical_bins(p.bins, "surface-spherical-pca");
  validate_samples(p.samples, "surface-spherical-pca");
}

SurfaceSphericalPcaHistogram::SurfaceSphericalPcaHistogram(SurfaceSphericalPcaParameters params)
    : DescriptorWithParameters(params, Metric::L2) {
  validate(params_);
}

std::string_view SurfaceSphericalPcaHistogram::summary() const {
  return "spherical-coordinate histogram of surface area in the principal axes (SHsp)";
}

std::string_view SurfaceSphericalPcaHistogram::citation() const { return shape_histogram_citation; }

Eigen::VectorXd SurfaceSphericalPcaHistogram::compute(const FrameContext& frame) const {
  return pca_spherical_histogram(surface_points(frame, params_.samples, hash_name(name())), params_.bins,
                                 frame.reference_length());
}

std::vector<ParameterField> describe(VolumeSphericalPcaParameters& p) {
  std::vector<ParameterField> fields;
  describe_spherical_bins(p.bins, fields);
  describe_volume_sampling(p.volume, fields);
  return fields;
}

void validate(const VolumeSphericalPcaParameters& p) {
  validate_spherical_bins(p.bins, "volume-spherical-pca");
  validate_volume_sampling(p.volume, "volume-spherical-pca");
}

VolumeSphericalPcaHistogram::VolumeSphericalPcaHistogram(VolumeSphericalPcaParameters params)
    : DescriptorWithParameters(params, Metric::L2) {
  validate(params_);
}

std::string_view VolumeSphericalPcaHistogram::summary() const {
  return "spherical-coordinate histogram of the interior volume in the principal axes (SHvp)";
}

std::string_view VolumeSphericalPcaHistogram::citation() const { return shape_histogram_citation; }

Eigen::VectorXd VolumeSphericalPcaHistogram::compute(const FrameContext& frame) const {
  return pca_spherical_histogram(volume_points(frame, params_.volume), params_.bins, frame.reference_length());
}

}  // namespace seqsim
