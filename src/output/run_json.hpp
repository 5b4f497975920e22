#pragma once
// The parts of run.json that writing a run and continuing one (--append) both need.

#include <nlohmann/json.hpp>

#include "seqsim/descriptors/descriptor.hpp"

namespace seqsim {

/// A descriptor's "parameters" object of run.json: every effective value, typed as declared.
nlohmann::json descriptor_parameters_json(const Descriptor& descriptor);

}  // namespace seqsim
