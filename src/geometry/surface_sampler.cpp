#include "seqsim/geometry/surface_sampler.hpp"

#include <algorithm>
#include <cmath>

#include "seqsim/core/error.hpp"

namespace seqsim {

SurfaceSampler::SurfaceSampler(const TriangleSoup& mesh, const Eigen::VectorXd& areas) : mesh_(mesh) {
  cumulative_.resize(static_cast<std::size_t>(areas.size()));
  double sum = 0.0;
  for (Eigen::Index f = 0; f < areas.size(); ++f) cumulative_[static_cast<std::size_t>(f)] = (sum += areas[f]);
  if (!(sum > 0.0)) throw NumericalError("cannot sample a surface of zero area");
  for (double& c : cumulative_) c /= sum;
  cumulative_.back() = 1.0;
}

Eigen::Vector3d SurfaceSampler::sample(Rng& rng) const {
  const double u = rng.uniform();
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), u);
  const Eigen::Index f = std::min<Eigen::Index>(it - cumulative_.begin(), mesh_.F.rows() - 1);
  const double s = std::sqrt(rng.uniform());
  const double r2 = rng.uniform();
  const Eigen::Vector3d a = mesh_.V.row(mesh_.F(f, 0));
  const Eigen::Vector3d b = mesh_.V.row(mesh_.F(f, 1));
  const Eigen::Vector3d c = mesh_.V.row(mesh_.F(f, 2));
  return (1.0 - s) * a + s * (1.0 - r2) * b + s * r2 * c;
}

}  // namespace seqsim
