#include "seqsim/descriptors/registry.hpp"

#include <utility>

#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/families.hpp"
#include "seqsim/descriptors/fused_descriptor.hpp"
#include "seqsim/descriptors/spectral_descriptors.hpp"
#include "seqsim/descriptors/template_descriptors.hpp"

namespace seqsim {
namespace {

const std::vector<std::pair<std::string, std::string>> aliases = {{"shell", "surface-shell"}};

}  // namespace

const std::vector<const DescriptorFamily*>& descriptor_families() {
  static const std::vector<const DescriptorFamily*> families = {
      &shape_distribution_family(), &shape_histogram_family(), &surface_signature_family(),
      &pose_oblivious_family(),     &spectral_family(),        &template_family(),
      &fusion_family(),
  };
  return families;
}

std::vector<std::string> descriptor_names() {
  std::vector<std::string> names;
  for (const DescriptorFamily* family : descriptor_families())
    for (std::string& name : family->descriptor_names()) names.push_back(std::move(name));
  return names;
}

const DescriptorFamily& family_of(const std::string& name) {
  std::string canonical = name;
  for (const auto& [alias, target] : aliases)
    if (alias == name) canonical = target;
  for (const DescriptorFamily* family : descriptor_families())
    for (const std::string& member : family->descriptor_names())
      if (member == canonical) return *family;
  std::string known;
  for (const std::string& member : descriptor_names()) known += (known.empty() ? "" : ", ") + member;
  throw OptionError("unknown descriptor '" + name + "' (known: " + known + ")");
}

std::unique_ptr<Descriptor> make_descriptor(const std::string& name) {
  std::string canonical = name;
  for (const auto& [alias, target] : aliases)
    if (alias == name) canonical = target;
  return family_of(canonical).make(canonical);
}

}  // namespace seqsim
