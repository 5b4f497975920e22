// The families whose descriptors are a plain list: one line per descriptor.

#include "seqsim/descriptors/families.hpp"

#include "seqsim/descriptors/cdf_histogram.hpp"
#include "seqsim/descriptors/cf_histogram.hpp"
#include "seqsim/descriptors/d1_shape_distribution.hpp"
#include "seqsim/descriptors/d2_shape_distribution.hpp"
#include "seqsim/descriptors/df_histogram.hpp"
#include "seqsim/descriptors/spherical_harmonics.hpp"
#include "seqsim/descriptors/spherical_histogram_pca.hpp"
#include "seqsim/descriptors/spherical_histogram_rotation.hpp"
#include "seqsim/descriptors/spin_image.hpp"
#include "seqsim/descriptors/surface_shell_histogram.hpp"
#include "seqsim/descriptors/volume_shell_histogram.hpp"

namespace seqsim {
namespace {

template <class T>
std::unique_ptr<Descriptor> make() {
  return std::make_unique<T>();
}

}  // namespace

const DescriptorFamily& shape_distribution_family() {
  static const ListedFamily family("shape-distributions", {
                                                              {"d2", make<D2ShapeDistribution>},
                                                              {"d1", make<D1ShapeDistribution>},
                                                          });
  return family;
}

const DescriptorFamily& shape_histogram_family() {
  static const ListedFamily family("shape-histograms",
                                   {
                                       {"surface-shell", make<SurfaceShellHistogram>},
                                       {"surface-spherical-pca", make<SurfaceSphericalPcaHistogram>},
                                       {"surface-spherical-rotation", make<SurfaceSphericalRotationHistogram>},
                                       {"volume-shell", make<VolumeShellHistogram>},
                                       {"volume-spherical-pca", make<VolumeSphericalPcaHistogram>},
                                       {"volume-spherical-rotation", make<VolumeSphericalRotationHistogram>},
                                   });
  return family;
}

const DescriptorFamily& surface_signature_family() {
  static const ListedFamily family("spin-image-and-harmonics", {
                                                                   {"spin-image", make<SpinImage>},
                                                                   {"spherical-harmonics", make<SphericalHarmonicsDescriptor>},
                                                               });
  return family;
}

const DescriptorFamily& pose_oblivious_family() {
  static const ListedFamily family("pose-oblivious", {
                                                         {"df", make<DFHistogram>},
                                                         {"cf", make<CFHistogram>},
                                                         {"cdf", make<CDFHistogram>},
                                                     });
  return family;
}

}  // namespace seqsim
