#pragma once
// Checks every descriptor must pass: invariances and determinism, run over the shared shapes.

#include <catch2/catch.hpp>

#include "seqsim/descriptors/descriptor.hpp"
#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim::test {

/// The descriptor of \p mesh as the pipeline would compute it for a one-frame run.
inline Eigen::VectorXd describe_frame(const Descriptor& descriptor, const TriangleSoup& mesh,
                                      std::uint64_t seed = 7) {
  const FrameContext frame(mesh, 0, seed, RunContext::from_first_frame(mesh));
  return descriptor.compute(frame);
}

/// A copy with vertices relabelled by a fixed permutation and faces listed in another order.
inline TriangleSoup relabelled(const TriangleSoup& mesh) {
  const Eigen::Index n = mesh.V.rows(), m = mesh.F.rows();
  std::vector<int> new_index(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) new_index[static_cast<std::size_t>(i)] = static_cast<int>((i * 7919 + 13) % n);
  // 7919 is prime: for meshes whose vertex count it does not divide this is a permutation.
  TriangleSoup out;
  out.V.resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) out.V.row(new_index[static_cast<std::size_t>(i)]) = mesh.V.row(i);
  out.F.resize(m, 3);
  for (Eigen::Index f = 0; f < m; ++f) {
    const Eigen::Index g = m - 1 - f;  // reversed face order, corners rotated
    for (int k = 0; k < 3; ++k) out.F(f, k) = new_index[static_cast<std::size_t>(mesh.F(g, (k + 1) % 3))];
  }
  return out;
}

}  // namespace seqsim::test
