// Computes D2 of a sphere through the installed library; exits 0 when the histogram sums to 1.
#include <cmath>
#include <cstdio>

#include "seqsim/descriptors/registry.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "seqsim/version.hpp"

int main() {
  const seqsim::TriangleSoup sphere = seqsim::icosphere(3, 1.0);
  const auto d2 = seqsim::make_descriptor("d2");
  d2->set_parameter("samples", "10000");
  const seqsim::FrameContext frame(sphere, 0, 1, seqsim::RunContext::from_first_frame(sphere));
  const double sum = d2->compute(frame).sum();
  std::printf("seqsim %s: d2 of a sphere sums to %.6f\n", seqsim::version_string, sum);
  return std::abs(sum - 1.0) < 1e-9 ? 0 : 1;
}
