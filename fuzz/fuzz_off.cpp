// libFuzzer harness for parse_off: any bytes give a valid mesh or an InputError, nothing else.
// Build and run: see fuzz/README.md.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "seqsim/core/error.hpp"
#include "seqsim/io/mesh_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const seqsim::LoadedMesh m = seqsim::parse_off(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.off");
    // What the reader returns must be usable as is: faces index existing vertices.
    for (Eigen::Index f = 0; f < m.mesh.F.rows(); ++f)
      for (int k = 0; k < 3; ++k)
        if (m.mesh.F(f, k) < 0 || m.mesh.F(f, k) >= m.mesh.V.rows()) __builtin_trap();
    if (!m.mesh.V.allFinite() || m.mesh.F.rows() == 0) __builtin_trap();
  } catch (const seqsim::InputError&) {
  }
  return 0;
}
