#include "seqsim/descriptors/d1_shape_distribution.hpp"

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/sampled_histogram.hpp"
#include "seqsim/geometry/surface_sampler.hpp"

namespace seqsim {

std::vector<ParameterField> describe(D1Parameters& p) {
  return {{"samples", &p.samples, "random surface points (as D2: N = 1 million)"},
          {"bins", &p.bins, "histogram bins (Osada et al. 2002, 4.2: 64)"},
          {"radius", &p.radius, "histogram covers [0, radius x L], L = run length unit (first frame's centroid-ball diameter)"}};
}

void validate(const D1Parameters& p) {
  if (p.samples < 1) throw OptionError("d1.samples must be at least 1");
  if (p.bins < 1) throw OptionError("d1.bins must be at least 1");
  if (!(p.radius > 0.0)) throw OptionError("d1.radius must be positive");
}

D1ShapeDistribution::D1ShapeDistribution(D1Parameters params) : DescriptorWithParameters(params, Metric::L2) {
  validate(params_);
}

std::string_view D1ShapeDistribution::summary() const {
  return "histogram of distances from the surface centre of mass to random surface points";
}

std::string_view D1ShapeDistribution::citation() const {
  return "Osada et al., Shape distributions, ACM TOG 2002, section 3 (D1)";
}

Eigen::VectorXd D1ShapeDistribution::compute(const FrameContext& frame) const {
  if (!(frame.total_area() > 0.0)) throw NumericalError("d1: the surface has zero area");
  const SurfaceSampler sampler(frame.mesh(), frame.face_areas());
  const Eigen::Vector3d centre = frame.surface_centroid();
  const double upper = params_.radius * frame.reference_length();
  return sampled_histogram(params_.samples, params_.bins, frame.seed(), hash_name(name()), [&](Rng& rng) {
    return clamped_bin((sampler.sample(rng) - centre).norm(), upper, params_.bins);
  });
}

}  // namespace seqsim
