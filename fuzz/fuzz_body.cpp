// libFuzzer harness for .body files: any bytes give proportions that are finite and positive
// (belly: not negative), or an InputError, nothing else. Build and run: see fuzz/README.md.

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "seqsim/core/error.hpp"
#include "seqsim/sequences/body_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  seqsim::SequenceFile file;
  file.name = "fuzz";
  file.path = "fuzz.body";
  file.text.assign(reinterpret_cast<const char*>(data), size);
  try {
    const seqsim::BodyProportions p = seqsim::parse_body_file(file).proportions;
    for (double v : {p.leg_length, p.arm_length, p.trunk_length, p.trunk_width, p.trunk_thickness, p.limb_thickness,
                     p.shoulder_width, p.head_size})
      if (!(std::isfinite(v) && v > 0.0)) __builtin_trap();
    if (!(std::isfinite(p.belly) && p.belly >= 0.0)) __builtin_trap();
  } catch (const seqsim::InputError&) {
  }
  return 0;
}
