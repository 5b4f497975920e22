#pragma once
// The parts of run.json that writing a run and continuing one (--append) both need.

#include <nlohmann/json.hpp>

#include "seqsim/descriptors/descriptor.hpp"

namespace seqsim {

/// run.json's "sampling": how this seqsim draws what its descriptors sample. A run made with
/// other draws (an earlier seqsim seeded each frame by its position and drew CF's sources at
/// random) cannot be continued with --append: its rows would not be comparable with new ones.
inline constexpr const char* sampling_scheme = "one seed for every frame; CF by the midpoint rule";

/// A descriptor's "parameters" object of run.json: every effective value, typed as declared.
nlohmann::json descriptor_parameters_json(const Descriptor& descriptor);

}  // namespace seqsim
