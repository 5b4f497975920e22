#include "seqsim/descriptors/family.hpp"

#include "seqsim/core/error.hpp"

namespace seqsim {

bool DescriptorFamily::configure(const FamilyOption& option, const std::vector<std::string>&,
                                 const std::vector<std::shared_ptr<Descriptor>>&, const FamilySetup&) const {
  throw OptionError("--" + option.name + ": the " + std::string(name()) + " family declares it but does not apply it");
}

ListedFamily::ListedFamily(std::string name, std::vector<std::pair<std::string, Factory>> descriptors)
    : name_(std::move(name)), descriptors_(std::move(descriptors)) {}

std::vector<std::string> ListedFamily::descriptor_names() const {
  std::vector<std::string> names;
  for (const auto& entry : descriptors_) names.push_back(entry.first);
  return names;
}

std::unique_ptr<Descriptor> ListedFamily::make(const std::string& name) const {
  for (const auto& [entry_name, factory] : descriptors_)
    if (entry_name == name) return factory();
  throw OptionError("the " + name_ + " family has no descriptor '" + name + "'");
}

}  // namespace seqsim
