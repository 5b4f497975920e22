#pragma once
/// \file
/// The one list of descriptors seqsim knows (no static self-registration: add new ones here).

#include <memory>
#include <string>
#include <vector>

#include "seqsim/descriptors/descriptor.hpp"

namespace seqsim {

/// Names of all registered descriptors, in the order they are listed and computed.
std::vector<std::string> descriptor_names();

/// A new descriptor with default parameters. Accepts the short alias "shell" for surface-shell.
/// \throw OptionError for an unknown name, listing the known ones.
std::unique_ptr<Descriptor> make_descriptor(const std::string& name);

}  // namespace seqsim
