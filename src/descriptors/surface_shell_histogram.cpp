#include "seqsim/descriptors/surface_shell_histogram.hpp"

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/sampled_histogram.hpp"
#include "seqsim/geometry/surface_sampler.hpp"

namespace seqsim {

std::vector<ParameterField> describe(SurfaceShellParameters& p) {
  return {{"shells", &p.shells, "concentric shells about the centre of mass (temporal-sequence paper 5.1.3: Ns = 10)"},
          {"radius", &p.radius, "outer radius in units of L = run length unit (first frame's centroid-ball diameter)"},
          {"samples", &p.samples, "area-weighted surface samples (as D2: 1 million)"}};
}

void validate(const SurfaceShellParameters& p) {
  if (p.shells < 1) throw OptionError("surface-shell.shells must be at least 1");
  if (!(p.radius > 0.0)) throw OptionError("surface-shell.radius must be positive");
  if (p.samples < 1) throw OptionError("surface-shell.samples must be at least 1");
}

SurfaceShellHistogram::SurfaceShellHistogram(SurfaceShellParameters params)
    : DescriptorWithParameters(params, Metric::L2) {
  validate(params_);
}

std::string_view SurfaceShellHistogram::summary() const {
  return "fraction of surface area in concentric shells about the centre of mass (SHss)";
}

std::string_view SurfaceShellHistogram::citation() const {
  return "Ankerst et al., 3D shape histograms, SSD 1999; Huang, Hilton, Starck, 3DIM 2007, 3.3";
}

Eigen::VectorXd SurfaceShellHistogram::compute(const FrameContext& frame) const {
  if (!(frame.total_area() > 0.0)) throw NumericalError("surface-shell: the surface has zero area");
  const SurfaceSampler sampler(frame.mesh(), frame.face_areas());
  const Eigen::Vector3d centre = frame.surface_centroid();
  const double outer = params_.radius * frame.reference_length();
  return sampled_histogram(params_.samples, params_.shells, frame.seed(), hash_name(name()), [&](Rng& rng) {
    return clamped_bin((sampler.sample(rng) - centre).norm(), outer, params_.shells);
  });
}

}  // namespace seqsim
