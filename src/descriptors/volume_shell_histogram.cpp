#include "seqsim/descriptors/volume_shell_histogram.hpp"

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/shape_histogram.hpp"

namespace seqsim {

std::vector<ParameterField> describe(VolumeShellParameters& p) {
  std::vector<ParameterField> fields = {
      {"shells", &p.shells, "concentric shells about the centre of mass (temporal-sequence paper 5.1.3: Ns = 10)"},
      {"radius", &p.radius, "outer radius in units of L = run length unit (first frame's centroid-ball diameter)"}};
  describe_volume_sampling(p.volume, fields);
  return fields;
}

void validate(const VolumeShellParameters& p) {
  if (p.shells < 1) throw OptionError("volume-shell.shells must be at least 1");
  if (!(p.radius > 0.0)) throw OptionError("volume-shell.radius must be positive");
  validate_volume_sampling(p.volume, "volume-shell");
}

VolumeShellHistogram::VolumeShellHistogram(VolumeShellParameters params)
    : DescriptorWithParameters(params, Metric::L2) {
  validate(params_);
}

std::string_view VolumeShellHistogram::summary() const {
  return "fraction of the interior volume in concentric shells about the centre of mass (SHvs)";
}

std::string_view VolumeShellHistogram::citation() const { return shape_histogram_citation; }

Eigen::VectorXd VolumeShellHistogram::compute(const FrameContext& frame) const {
  return shell_histogram(volume_points(frame, params_.volume), params_.radius * frame.reference_length(),
                         params_.shells);
}

}  // namespace seqsim
