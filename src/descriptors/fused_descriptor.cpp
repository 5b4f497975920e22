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

namespace {

/// [K, dim_1 .. dim_K, part_1 .. part_K]: the lengths travel with the vector, so the distance of
/// two vectors needs nothing else (a vector read back from features.npy included); bound keys
/// have the same layout.
Eigen::VectorXd pack_parts(const std::vector<Eigen::VectorXd>& parts) {
  const auto count = static_cast<Eigen::Index>(parts.size());
  Eigen::Index total = 1 + count;
  for (const Eigen::VectorXd& part : parts) total += part.size();
  Eigen::VectorXd packed(total);
  packed(0) = static_cast<double>(count);
  Eigen::Index offset = 1 + count;
  for (Eigen::Index k = 0; k < count; ++k) {
    const Eigen::VectorXd& part = parts[static_cast<std::size_t>(k)];
    packed(1 + k) = static_cast<double>(part.size());
    packed.segment(offset, part.size()) = part;
    offset += part.size();
  }
  return packed;
}

}  // namespace

Eigen::VectorXd FusedDescriptor::compute(const FrameContext& frame) const {
  std::vector<Eigen::VectorXd> parts;
  parts.reserve(components_.size());
  for (const auto& component : components_) {
    Eigen::VectorXd part = frame_descriptor_vector(frame, *component);
    if (part.size() == 0 || !part.allFinite())
      throw NumericalError("component " + std::string(component->name()) + " gave no finite vector");
    parts.push_back(std::move(part));
  }
  return pack_parts(parts);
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

/// f(k, part of a, part of b) for each component k of two packed vectors (or keys) \p a and \p b.
template <class PerComponent>
std::vector<double> FusedDescriptor::per_component(ConstVectorRef a, ConstVectorRef b, PerComponent f) const {
  const std::vector<Eigen::Index> lengths = component_lengths(a, components_.size());
  if (component_lengths(b, components_.size()) != lengths)
    throw NumericalError("fused: the two vectors' components differ in length");
  std::vector<double> values(components_.size());
  Eigen::Index offset = 1 + static_cast<Eigen::Index>(components_.size());
  for (std::size_t k = 0; k < components_.size(); ++k) {
    values[k] = f(*components_[k], a.segment(offset, lengths[k]), b.segment(offset, lengths[k]));
    offset += lengths[k];
  }
  return values;
}

double FusedDescriptor::distance(ConstVectorRef a, ConstVectorRef b) const {
  return fused_distance(weights_, per_component(a, b, [](const Descriptor& component, ConstVectorRef x, ConstVectorRef y) {
                          return component.distance(x, y);
                        }));
}

void FusedDescriptor::distances(const std::vector<ConstVectorRef>& a, const std::vector<ConstVectorRef>& b,
                                double* out) const {
  if (a.empty() || b.empty()) return;
  // Vectors whose components differ in length get distance()'s message, pair by pair.
  const std::vector<Eigen::Index> lengths = component_lengths(a.front(), components_.size());
  for (const auto* set : {&a, &b})
    for (const ConstVectorRef& v : *set)
      if (component_lengths(v, components_.size()) != lengths) return Descriptor::distances(a, b, out);
  const std::size_t pairs = a.size() * b.size();
  std::vector<std::vector<double>> parts(components_.size(), std::vector<double>(pairs));
  Eigen::Index offset = 1 + static_cast<Eigen::Index>(components_.size());
  for (std::size_t k = 0; k < components_.size(); ++k) {
    std::vector<ConstVectorRef> a_k, b_k;
    for (const ConstVectorRef& v : a) a_k.emplace_back(v.segment(offset, lengths[k]));
    for (const ConstVectorRef& v : b) b_k.emplace_back(v.segment(offset, lengths[k]));
    components_[k]->distances(a_k, b_k, parts[k].data());
    offset += lengths[k];
  }
  std::vector<double> values(components_.size());
  for (std::size_t pair = 0; pair < pairs; ++pair) {
    for (std::size_t k = 0; k < components_.size(); ++k) values[k] = parts[k][pair];
    out[pair] = fused_distance(weights_, values);
  }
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
  return pack_parts(parts);  // the vector's layout, so component_lengths() reads it
}

Eigen::VectorXd FusedDescriptor::neighbor_proxy(ConstVectorRef vector) const {
  // The components' proxies, each times w_k / s_k as in the fused distance (an L2 of the parts
  // where the distance sums them: a ranking proxy, not a bound).
  const std::vector<Eigen::Index> lengths = component_lengths(vector, components_.size());
  std::vector<Eigen::VectorXd> parts;
  Eigen::Index offset = 1 + static_cast<Eigen::Index>(components_.size()), size = 0;
  for (std::size_t k = 0; k < components_.size(); ++k) {
    const FusionComponent& c = weights_.components[k];
    parts.push_back(components_[k]->neighbor_proxy(vector.segment(offset, lengths[k])) * (c.weight / c.scale));
    size += parts.back().size();
    offset += lengths[k];
  }
  Eigen::VectorXd proxy(size);
  Eigen::Index at = 0;
  for (const auto& part : parts) proxy.segment(at, part.size()) = part, at += part.size();
  return proxy;
}

double FusedDescriptor::distance_lower_bound(ConstVectorRef key_a, ConstVectorRef key_b) const {
  // The weights are not negative and the scales positive, so a sum of lower bounds bounds the sum.
  return fused_distance(weights_, per_component(key_a, key_b, [](const Descriptor& component, ConstVectorRef x,
                                                                 ConstVectorRef y) {
                          return component.has_distance_bound() ? component.distance_lower_bound(x, y)
                                                                : component.distance(x, y);
                        }));
}

namespace {

std::unique_ptr<Descriptor> make_fused() { return std::make_unique<FusedDescriptor>(); }

}  // namespace

const DescriptorFamily& fusion_family() {
  static const ListedFamily family("fusion", {{"fused", make_fused}});
  return family;
}

}  // namespace seqsim
