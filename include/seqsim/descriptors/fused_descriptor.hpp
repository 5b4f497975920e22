#pragma once
/// \file
/// `fused`: the learned weighted sum of other descriptors' distances (similarity/fusion.hpp).
/// Its vector is [K, length_1 .. length_K, the K components' vectors], the components computed
/// with the weights file's parameters (not the run's -p settings for those descriptors, and
/// without family options such as --dictionary); its distance is sum_k w_k d_k / s_k, each d_k the component's own distance
/// (rotation search included). `-d fused` alone computes only what its components need.

#include <memory>
#include <string>
#include <vector>

#include "seqsim/descriptors/descriptor.hpp"
#include "seqsim/descriptors/family.hpp"
#include "seqsim/similarity/fusion.hpp"

namespace seqsim {

struct FusedParameters {
  /// A weights file from `seqsim learn-fusion`, or "built-in" for the weights seqsim ships.
  std::string weights = "built-in";
};
void describe(ParameterList& list, FusedParameters& p);

class FusedDescriptor : public DescriptorWithParameters<FusedParameters> {
 public:
  /// With the built-in weights.
  FusedDescriptor();
  /// With \p weights (validated). \throw InputError for an invalid file, OptionError for a
  /// component that is not a registered descriptor or a parameter it rejects.
  explicit FusedDescriptor(FusionWeights weights);

  std::string_view name() const override { return "fused"; }
  std::string_view summary() const override;
  std::string_view citation() const override;
  Metric default_metric() const override { return Metric::L2; }
  /// What every component claims.
  Invariance invariance() const override;
  bool uses_metric() const override { return false; }

  Eigen::VectorXd compute(const FrameContext& frame) const override;
  double distance(ConstVectorRef a, ConstVectorRef b) const override;
  /// Each component's distances of the pairs together (Descriptor::distances), then summed as distance() sums them.
  void distances(const std::vector<ConstVectorRef>& a, const std::vector<ConstVectorRef>& b, double* out) const override;
  /// When some component has a bound: sum_k w_k b_k / s_k, b_k the component's bound where it
  /// has one, else its distance (the key then holds the component's vector itself).
  bool has_distance_bound() const override;
  Eigen::VectorXd neighbor_proxy(ConstVectorRef vector) const override;
  Eigen::VectorXd distance_bound_key(ConstVectorRef vector) const override;
  double distance_lower_bound(ConstVectorRef key_a, ConstVectorRef key_b) const override;

  const FusionWeights& weights() const { return weights_; }
  /// The component descriptors, in the weights file's order.
  const std::vector<std::shared_ptr<const Descriptor>>& components() const { return components_; }

 protected:
  /// Loads the weights file a new `weights` value names.
  void assign_parameter(const Parameter& field, const std::string& value) override;

 private:
  void set_weights(FusionWeights weights);
  template <class PerComponent>
  std::vector<double> per_component(ConstVectorRef a, ConstVectorRef b, PerComponent f) const;

  FusionWeights weights_;
  std::vector<std::shared_ptr<const Descriptor>> components_;
};

/// The family of the one fused descriptor.
const DescriptorFamily& fusion_family();

}  // namespace seqsim
