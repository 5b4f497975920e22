#pragma once
/// \file
/// Area-weighted uniform random points on a triangle mesh (Osada et al. 2002, section 4.1).

#include <vector>

#include "seqsim/core/random.hpp"
#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

/// Draws points uniformly per unit area: a triangle with probability proportional to its area
/// by Walker's alias method (O(1) per draw: a binary search over 20k cumulative areas costs
/// several cache misses and made D2 twice as slow), then a uniform point in it,
/// p = (1 - sqrt r1) a + sqrt r1 (1 - r2) b + sqrt r1 r2 c (Osada et al. 2002, 4.1).
class SurfaceSampler {
 public:
  /// \pre the mesh has positive total area. Keeps a reference to \p mesh.
  SurfaceSampler(const TriangleSoup& mesh, const Eigen::VectorXd& areas);
  Eigen::Vector3d sample(Rng& rng) const;

 private:
  const TriangleSoup& mesh_;
  std::vector<double> keep_probability_;  // alias table: keep face i with this probability,
  std::vector<int> alias_;                // otherwise take alias_[i]
};

}  // namespace seqsim
