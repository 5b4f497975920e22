#pragma once
/// \file
/// The one list of descriptor families seqsim knows (no static self-registration): a new family
/// is one line here, a new descriptor one line in its family.

#include <memory>
#include <string>
#include <vector>

#include "seqsim/descriptors/descriptor.hpp"
#include "seqsim/descriptors/family.hpp"

namespace seqsim {

/// Every family, in the order their descriptors are listed and computed.
const std::vector<const DescriptorFamily*>& descriptor_families();

/// Names of all registered descriptors, family by family.
std::vector<std::string> descriptor_names();

/// The family of descriptor \p name (or of its alias). \throw OptionError for an unknown name.
const DescriptorFamily& family_of(const std::string& name);

/// A new descriptor with default parameters. Accepts the short alias "shell" for surface-shell.
/// \throw OptionError for an unknown name, listing the known ones.
std::unique_ptr<Descriptor> make_descriptor(const std::string& name);

}  // namespace seqsim
