// libFuzzer harness for .motion files: any bytes parse into a motion whose channels evaluate to
// finite values, or give an InputError (parsing) or a NumericalError (evaluation), nothing else.
// Build and run: see fuzz/README.md.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "seqsim/core/error.hpp"
#include "seqsim/sequences/motion_file.hpp"

namespace {

bool finite(const seqsim::MotionChannels& c) {
  std::vector<double> values = {c.trunk_lean, c.pelvis_twist, c.chest_twist, c.side_bend, c.root_x, c.root_z, c.lift};
  for (const seqsim::LimbAngles& l : c.limbs)
    values.insert(values.end(), {l.hip_flexion, l.hip_abduction, l.knee_flexion, l.ankle_dorsiflexion, l.arm_swing,
                                 l.arm_abduction, l.elbow_flexion});
  for (const seqsim::AxisRotation& r : c.pelvis) {
    if (r.axis < 0 || r.axis > 2) return false;
    values.push_back(r.degrees);
  }
  for (double v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  seqsim::SequenceFile file;
  file.name = "fuzz";
  file.path = "fuzz.motion";
  file.text.assign(reinterpret_cast<const char*>(data), size);
  try {
    const seqsim::MotionDefinition motion(file);
    for (double t : {0.0, 0.37, 1.0}) {
      try {
        if (!finite(motion.evaluate(t, seqsim::MotionVariation{}, 1.7))) __builtin_trap();
      } catch (const seqsim::NumericalError&) {
      }
    }
  } catch (const seqsim::InputError&) {
  }
  return 0;
}
