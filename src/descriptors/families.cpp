// The families whose descriptors are a plain list: one line per descriptor.

#include "seqsim/descriptors/families.hpp"

#include "seqsim/descriptors/cdf_histogram.hpp"
#include "seqsim/descriptors/cf_histogram.hpp"
#include "seqsim/descriptors/d1_shape_distribution.hpp"
#include "seqsim/descriptors/d2_shape_distribution.hpp"
#include "seqsim/descriptors/df_histogram.hpp"
#include "seqsim/descriptors/pose_oblivious_values.hpp"
#include "seqsim/descriptors/spherical_harmonics.hpp"
#include "seqsim/descriptors/shape_histogram_descriptor.hpp"
#include "seqsim/descriptors/spin_image.hpp"

namespace seqsim {
namespace {

template <class T>
std::unique_ptr<Descriptor> make_default() {
  return std::make_unique<T>();
}

}  // namespace

const DescriptorFamily& shape_distribution_family() {
  static const ListedFamily family("shape-distributions", {
                                                              {"d2", make_default<D2ShapeDistribution>},
                                                              {"d1", make_default<D1ShapeDistribution>},
                                                          });
  return family;
}

template <HistogramSampling sampling, HistogramPartition partition>
std::unique_ptr<Descriptor> make_histogram() {
  return std::make_unique<ShapeHistogram>(sampling, partition);
}

const DescriptorFamily& shape_histogram_family() {
  using S = HistogramSampling;
  using P = HistogramPartition;
  static const ListedFamily family("shape-histograms",
                                   {
                                       {"surface-shell", make_histogram<S::surface, P::shells>},
                                       {"surface-spherical-pca", make_histogram<S::surface, P::spherical_pca>},
                                       {"surface-spherical-rotation", make_histogram<S::surface, P::spherical_rotation>},
                                       {"volume-shell", make_histogram<S::volume, P::shells>},
                                       {"volume-spherical-pca", make_histogram<S::volume, P::spherical_pca>},
                                       {"volume-spherical-rotation", make_histogram<S::volume, P::spherical_rotation>},
                                   });
  return family;
}

const DescriptorFamily& surface_signature_family() {
  static const ListedFamily family("spin-image-and-harmonics", {
                                                                   {"spin-image", make_default<SpinImage>},
                                                                   {"spherical-harmonics", make_default<SphericalHarmonicsDescriptor>},
                                                               });
  return family;
}

/// The pose-oblivious family, and --per-vertex df,cf: each frame's per-vertex DF / CF values,
/// with the options of the selected df, cf or cdf (else the defaults), as per_vertex_writer().
class PoseObliviousFamily final : public ListedFamily {
 public:
  PoseObliviousFamily()
      : ListedFamily("pose-oblivious", {{"df", make_default<DFHistogram>},
                                        {"cf", make_default<CFHistogram>},
                                        {"cdf", make_default<CDFHistogram>}}) {}
  std::vector<FamilyOption> options() const override {
    return {{"per-vertex", "FIELDS",
             "df,cf: also write each frame's per-vertex DF / CF values (normalised, as binned by df, cf, cdf) to "
             "OUTPUT/per_vertex/<frame index>_<df|cf>.npy, #V x 1 float32"}};
  }
  bool configure(const FamilyOption&, const std::vector<std::string>& values,
                 const std::vector<std::shared_ptr<Descriptor>>& selected, const FamilySetup& setup) const override {
    setup.add_frame_hook(
        per_vertex_writer(setup.output_directory + "/per_vertex", option_list_items("per-vertex", values), selected));
    return true;  // written with the default options when no df, cf or cdf is selected
  }
};

const DescriptorFamily& pose_oblivious_family() {
  static const PoseObliviousFamily family;
  return family;
}

}  // namespace seqsim
