#pragma once
/// \file
/// Area-weighted uniform random points on a triangle mesh (Osada et al. 2002, section 4.1).

#include <algorithm>
#include <cmath>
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
  /// One point; inline, so that a loop drawing from several generators keeps their draws in flight together.
  Eigen::Vector3d sample(Rng& rng) const {
    const double u = rng.uniform() * static_cast<double>(alias_.size());
    const std::size_t slot = std::min(static_cast<std::size_t>(u), alias_.size() - 1);
    const Eigen::Index f = (u - static_cast<double>(slot) < keep_probability_[slot]) ? static_cast<Eigen::Index>(slot)
                                                                                     : alias_[slot];
    const double s = std::sqrt(rng.uniform());
    const double r2 = rng.uniform();
    const Eigen::Vector3d a = mesh_.V.row(mesh_.F(f, 0));
    const Eigen::Vector3d b = mesh_.V.row(mesh_.F(f, 1));
    const Eigen::Vector3d c = mesh_.V.row(mesh_.F(f, 2));
    return (1.0 - s) * a + s * (1.0 - r2) * b + s * r2 * c;
  }

 private:
  const TriangleSoup& mesh_;
  std::vector<double> keep_probability_;  // alias table: keep face i with this probability,
  std::vector<int> alias_;                // otherwise take alias_[i]
};

}  // namespace seqsim
