#include "seqsim/descriptors/d1_shape_distribution.hpp"

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/sampled_histogram.hpp"
#include "seqsim/geometry/surface_sampler.hpp"

namespace seqsim {

void describe(ParameterList& list, D1Parameters& p) {
  list.integer("samples", p.samples, Range::at_least(1), "random surface points (as D2: N = 1 million)");
  list.integer("bins", p.bins, Range::at_least(1), "histogram bins (Osada et al. 2002, 4.2: 64)");
  list.real("radius", p.radius, Range::positive(),
            "histogram covers [0, radius x L], L = run length unit (first frame's centroid-ball diameter)");
}

D1ShapeDistribution::D1ShapeDistribution(D1Parameters params) : DescriptorWithParameters(params, Metric::L2) {}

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
