#include "seqsim/descriptors/fused_descriptor.hpp"

#include <algorithm>
#include <cmath>

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/registry.hpp"

namespace seqsim {

void describe(ParameterList& list, FusedParameters& p) {
  list.text("weights", p.weights,
            "weights file from seqsim learn-fusion, or built-in (learned on the shared captures, docs/evaluation.md)");
}

FusedDescriptor::FusedDescriptor() : FusedDescriptor(default_fusion_weights()) {}

FusedDescriptor::FusedDescriptor(FusionWeights weights)
    : DescriptorWithParameters<FusedParameters>(FusedParameters{}, Metric::L2) {
  set_weights(std::move(weights));
}

std::string_view FusedDescriptor::summary() const {
  return "learned weighted sum of other descriptors' scaled distances (components: seqsim learn-fusion's weights file)";
}

std::string_view FusedDescriptor::citation() const {
  return "seqsim: weights learned by seqsim learn-fusion on runs with ground truth (docs/evaluation.md); "
         "the components' own papers";
}

void FusedDescriptor::set_weights(FusionWeights weights) {
  validate_fusion_weights(weights, "fused weights");
  std::vector<std::shared_ptr<const Descriptor>> components;
  for (const FusionComponent& component : weights.components) {
    if (component.descriptor == "fused") throw OptionError("fused: the fused distance cannot be its own component");
    std::shared_ptr<Descriptor> descriptor;
    try {
      descriptor = make_descriptor(component.descriptor);
      descriptor->set_metric(component.metric);
      for (const auto& [name, value] : component.parameters) descriptor->set_parameter(name, value);
    } catch (const OptionError& e) {
      throw OptionError("component " + component.descriptor + ": " + e.what());
    }
    components.push_back(std::move(descriptor));
  }
  weights_ = std::move(weights);
  components_ = std::move(components);
}

void FusedDescriptor::assign_parameter(const Parameter& field, const std::string& value) {
  if (value.empty()) throw OptionError("parameter fused.weights: empty; give a weights file or built-in");
  FusionWeights weights;
  try {
    weights = value == "built-in" ? default_fusion_weights() : read_fusion_weights(value);
  } catch (const InputError& e) {
    throw OptionError(std::string("parameter fused.weights=") + value + ": " + e.what());
  }
  const FusedParameters previous = params_;
  DescriptorWithParameters<FusedParameters>::assign_parameter(field, value);
  try {
    set_weights(std::move(weights));
  } catch (const Error& e) {
    params_ = previous;
    throw OptionError(std::string("parameter fused.weights=") + value + ": " + e.what());
  }
}

Invariance FusedDescriptor::invariance() const {
  Invariance all{Invariance::Rotation::any, true, true};
  for (const auto& component : components_) {
    const Invariance c = component->invariance();
    all.rotation = std::min(all.rotation, c.rotation);
    all.translation = all.translation && c.translation;
    all.scale = all.scale && c.scale;
  }
  return all;
}

Eigen::VectorXd FusedDescriptor::compute(const FrameContext& frame) const {
  std::vector<Eigen::VectorXd> parts;
  parts.reserve(components_.size());
  const auto count = static_cast<Eigen::Index>(components_.size());
  Eigen::Index total = 1 + count;
  for (const auto& component : components_) {
    Eigen::VectorXd part = component->compute(frame);
    if (part.size() == 0 || !part.allFinite())
      throw NumericalError("component " + std::string(component->name()) + " gave no finite vector");
    total += part.size();
    parts.push_back(std::move(part));
  }
  // [K, dim_1 .. dim_K, vector_1 .. vector_K]: the lengths travel with the vector, so the
  // distance of two vectors needs nothing else (a vector read back from features.npy included).
  Eigen::VectorXd vector(total);
  vector(0) = static_cast<double>(count);
  Eigen::Index offset = 1 + count;
  for (Eigen::Index k = 0; k < count; ++k) {
    const Eigen::VectorXd& part = parts[static_cast<std::size_t>(k)];
    vector(1 + k) = static_cast<double>(part.size());
    vector.segment(offset, part.size()) = part;
    offset += part.size();
  }
  return vector;
}

namespace {

/// The component lengths of a fused vector, checked against its size. \throw NumericalError.
std::vector<Eigen::Index> component_lengths(ConstVectorRef v, std::size_t components) {
  const auto count = static_cast<Eigen::Index>(components);
  if (v.size() < 1 + count || v(0) != static_cast<double>(count))
    throw NumericalError("fused: not a vector of this fused descriptor's " + std::to_string(components) + " components");
  std::vector<Eigen::Index> lengths;
  Eigen::Index total = 1 + count;
  for (Eigen::Index k = 0; k < count; ++k) {
    const double length = v(1 + k);
    if (!(length >= 1.0 && length <= static_cast<double>(v.size())) || length != std::floor(length))
      throw NumericalError("fused: component length " + std::to_string(length) + " is not a valid length");
    lengths.push_back(static_cast<Eigen::Index>(length));
    total += lengths.back();
  }
  if (total != v.size())
    throw NumericalError("fused: the component lengths add up to " + std::to_string(total) + " values, the vector has " +
                         std::to_string(v.size()));
  return lengths;
}

}  // namespace

double FusedDescriptor::distance(ConstVectorRef a, ConstVectorRef b) const {
  const std::vector<Eigen::Index> lengths = component_lengths(a, components_.size());
  if (component_lengths(b, components_.size()) != lengths)
    throw NumericalError("fused: the two vectors' components differ in length");
  std::vector<double> component_distances(components_.size());
  Eigen::Index offset = 1 + static_cast<Eigen::Index>(components_.size());
  for (std::size_t k = 0; k < components_.size(); ++k) {
    const auto part_a = a.segment(offset, lengths[k]), part_b = b.segment(offset, lengths[k]);
    component_distances[k] = components_[k]->distance(part_a, part_b);
    offset += lengths[k];
  }
  return fused_distance(weights_, component_distances);
}

bool FusedDescriptor::has_distance_bound() const {
  for (const auto& component : components_)
    if (component->has_distance_bound()) return true;
  return false;
}

Eigen::VectorXd FusedDescriptor::distance_bound_key(ConstVectorRef vector) const {
  const std::vector<Eigen::Index> lengths = component_lengths(vector, components_.size());
  std::vector<Eigen::VectorXd> parts;
  Eigen::Index offset = 1 + static_cast<Eigen::Index>(components_.size());
  for (std::size_t k = 0; k < components_.size(); ++k) {
    const auto part = vector.segment(offset, lengths[k]);
    if (components_[k]->has_distance_bound()) parts.push_back(components_[k]->distance_bound_key(part));
    else parts.emplace_back(part);
    offset += lengths[k];
  }
  // The same [K, lengths, parts] layout as the vector, so component_lengths() reads it.
  Eigen::Index total = 1 + static_cast<Eigen::Index>(parts.size());
  for (const Eigen::VectorXd& part : parts) total += part.size();
  Eigen::VectorXd key(total);
  key(0) = static_cast<double>(parts.size());
  offset = 1 + static_cast<Eigen::Index>(parts.size());
  for (std::size_t k = 0; k < parts.size(); ++k) {
    key(1 + static_cast<Eigen::Index>(k)) = static_cast<double>(parts[k].size());
    key.segment(offset, parts[k].size()) = parts[k];
    offset += parts[k].size();
  }
  return key;
}

double FusedDescriptor::distance_lower_bound(ConstVectorRef key_a, ConstVectorRef key_b) const {
  const std::vector<Eigen::Index> lengths = component_lengths(key_a, components_.size());
  if (component_lengths(key_b, components_.size()) != lengths)
    throw NumericalError("fused: the two bound keys' components differ in length");
  std::vector<double> bounds(components_.size());
  Eigen::Index offset = 1 + static_cast<Eigen::Index>(components_.size());
  for (std::size_t k = 0; k < components_.size(); ++k) {
    const auto part_a = key_a.segment(offset, lengths[k]), part_b = key_b.segment(offset, lengths[k]);
    const Descriptor& component = *components_[k];
    bounds[k] = component.has_distance_bound() ? component.distance_lower_bound(part_a, part_b)
                                               : component.distance(part_a, part_b);
    offset += lengths[k];
  }
  // The weights and scales are positive, so a sum of lower bounds bounds the sum.
  return fused_distance(weights_, bounds);
}

namespace {

std::unique_ptr<Descriptor> make_fused() { return std::make_unique<FusedDescriptor>(); }

}  // namespace

const DescriptorFamily& fusion_family() {
  static const ListedFamily family("fusion", {{"fused", make_fused}});
  return family;
}

}  // namespace seqsim
