#include "seqsim/descriptors/registry.hpp"

#include <functional>
#include <utility>

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/d1_shape_distribution.hpp"
#include "seqsim/descriptors/d2_shape_distribution.hpp"
#include "seqsim/descriptors/surface_shell_histogram.hpp"
// Includes of the volume / spherical histogram family (issue 4):
#include "seqsim/descriptors/spherical_harmonics.hpp"
#include "seqsim/descriptors/spherical_histogram_pca.hpp"
#include "seqsim/descriptors/spherical_histogram_rotation.hpp"
#include "seqsim/descriptors/spin_image.hpp"
#include "seqsim/descriptors/volume_shell_histogram.hpp"
// Includes of the pose-oblivious family (issue 5):
#include "seqsim/descriptors/cdf_histogram.hpp"
#include "seqsim/descriptors/cf_histogram.hpp"
#include "seqsim/descriptors/df_histogram.hpp"
// Includes of the spectral family (issue 7):
#include "seqsim/descriptors/spectral_descriptors.hpp"
// Includes of the template family (issue 8):
#include "seqsim/descriptors/template_descriptors.hpp"

namespace seqsim {
namespace {

using Factory = std::function<std::unique_ptr<Descriptor>()>;

const std::vector<std::pair<std::string, Factory>>& registry() {
  static const std::vector<std::pair<std::string, Factory>> entries = {
      {"d2", [] { return std::make_unique<D2ShapeDistribution>(); }},
      {"d1", [] { return std::make_unique<D1ShapeDistribution>(); }},
      {"surface-shell", [] { return std::make_unique<SurfaceShellHistogram>(); }},
      // Volume / spherical histogram family, spin image, spherical harmonics (issue 4):
      {"surface-spherical-pca", [] { return std::make_unique<SurfaceSphericalPcaHistogram>(); }},
      {"surface-spherical-rotation", [] { return std::make_unique<SurfaceSphericalRotationHistogram>(); }},
      {"volume-shell", [] { return std::make_unique<VolumeShellHistogram>(); }},
      {"volume-spherical-pca", [] { return std::make_unique<VolumeSphericalPcaHistogram>(); }},
      {"volume-spherical-rotation", [] { return std::make_unique<VolumeSphericalRotationHistogram>(); }},
      {"spin-image", [] { return std::make_unique<SpinImage>(); }},
      {"spherical-harmonics", [] { return std::make_unique<SphericalHarmonicsDescriptor>(); }},
      // Pose-oblivious family: shape diameter, centricity (issue 5):
      {"df", [] { return std::make_unique<DFHistogram>(); }},
      {"cf", [] { return std::make_unique<CFHistogram>(); }},
      {"cdf", [] { return std::make_unique<CDFHistogram>(); }},
      // Spectral family: HKS, SIHKS, WKS, IWKS on LBO and KLBO (issue 7):
      {"lbo-hks-fv", [] { return make_spectral_descriptor("lbo-hks-fv"); }},
      {"lbo-hks-sv", [] { return make_spectral_descriptor("lbo-hks-sv"); }},
      {"lbo-hks-moments", [] { return make_spectral_descriptor("lbo-hks-moments"); }},
      {"lbo-sihks-fv", [] { return make_spectral_descriptor("lbo-sihks-fv"); }},
      {"lbo-sihks-sv", [] { return make_spectral_descriptor("lbo-sihks-sv"); }},
      {"lbo-sihks-moments", [] { return make_spectral_descriptor("lbo-sihks-moments"); }},
      {"lbo-wks-fv", [] { return make_spectral_descriptor("lbo-wks-fv"); }},
      {"lbo-wks-sv", [] { return make_spectral_descriptor("lbo-wks-sv"); }},
      {"lbo-wks-moments", [] { return make_spectral_descriptor("lbo-wks-moments"); }},
      {"lbo-iwks-fv", [] { return make_spectral_descriptor("lbo-iwks-fv"); }},
      {"lbo-iwks-sv", [] { return make_spectral_descriptor("lbo-iwks-sv"); }},
      {"lbo-iwks-moments", [] { return make_spectral_descriptor("lbo-iwks-moments"); }},
      {"klbo-hks-fv", [] { return make_spectral_descriptor("klbo-hks-fv"); }},
      {"klbo-hks-sv", [] { return make_spectral_descriptor("klbo-hks-sv"); }},
      {"klbo-hks-moments", [] { return make_spectral_descriptor("klbo-hks-moments"); }},
      {"klbo-sihks-fv", [] { return make_spectral_descriptor("klbo-sihks-fv"); }},
      {"klbo-sihks-sv", [] { return make_spectral_descriptor("klbo-sihks-sv"); }},
      {"klbo-sihks-moments", [] { return make_spectral_descriptor("klbo-sihks-moments"); }},
      {"klbo-wks-fv", [] { return make_spectral_descriptor("klbo-wks-fv"); }},
      {"klbo-wks-sv", [] { return make_spectral_descriptor("klbo-wks-sv"); }},
      {"klbo-wks-moments", [] { return make_spectral_descriptor("klbo-wks-moments"); }},
      {"klbo-iwks-fv", [] { return make_spectral_descriptor("klbo-iwks-fv"); }},
      {"klbo-iwks-sv", [] { return make_spectral_descriptor("klbo-iwks-sv"); }},
      {"klbo-iwks-moments", [] { return make_spectral_descriptor("klbo-iwks-moments"); }},
      // Template family (issue 8):
      {"template-sphere-projection", [] { return make_template_descriptor("template-sphere-projection"); }},
      {"template-sphere-shepard", [] { return make_template_descriptor("template-sphere-shepard"); }},
      {"template-sphere-mvc", [] { return make_template_descriptor("template-sphere-mvc"); }},
      {"template-sphere-nearest", [] { return make_template_descriptor("template-sphere-nearest"); }},
      {"template-frame-projection", [] { return make_template_descriptor("template-frame-projection"); }},
      {"template-frame-shepard", [] { return make_template_descriptor("template-frame-shepard"); }},
      {"template-frame-mvc", [] { return make_template_descriptor("template-frame-mvc"); }},
      {"template-frame-nearest", [] { return make_template_descriptor("template-frame-nearest"); }},
      {"template-combined-projection", [] { return make_template_descriptor("template-combined-projection"); }},
      {"template-combined-shepard", [] { return make_template_descriptor("template-combined-shepard"); }},
      {"template-combined-mvc", [] { return make_template_descriptor("template-combined-mvc"); }},
      {"template-combined-nearest", [] { return make_template_descriptor("template-combined-nearest"); }},
  };
  return entries;
}

const std::vector<std::pair<std::string, std::string>> aliases = {{"shell", "surface-shell"}};

}  // namespace

std::vector<std::string> descriptor_names() {
  std::vector<std::string> names;
  for (const auto& entry : registry()) names.push_back(entry.first);
  return names;
}

std::unique_ptr<Descriptor> make_descriptor(const std::string& name) {
  std::string canonical = name;
  for (const auto& [alias, target] : aliases)
    if (alias == name) canonical = target;
  for (const auto& [entry_name, factory] : registry())
    if (entry_name == canonical) return factory();
  std::string known;
  for (const auto& entry : registry()) known += (known.empty() ? "" : ", ") + entry.first;
  throw OptionError("unknown descriptor '" + name + "' (known: " + known + ")");
}

}  // namespace seqsim
