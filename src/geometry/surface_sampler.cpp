#include "seqsim/geometry/surface_sampler.hpp"

#include <algorithm>
#include <cmath>

#include "seqsim/core/error.hpp"

namespace seqsim {

SurfaceSampler::SurfaceSampler(const TriangleSoup& mesh, const Eigen::VectorXd& areas) : mesh_(mesh) {
  const std::size_t n = static_cast<std::size_t>(areas.size());
  const double total = areas.sum();
  if (n == 0 || !(total > 0.0)) throw NumericalError("cannot sample a surface of zero area");
  // Vose's construction of the alias table: scaled probabilities below 1 are topped up by one
  // face from those above 1. Deterministic: the work lists are filled in face order.
  keep_probability_.resize(n);
  alias_.resize(n);
  std::vector<double> scaled(n);
  std::vector<int> small, large;
  for (std::size_t i = 0; i < n; ++i) {
    scaled[i] = areas[static_cast<Eigen::Index>(i)] * static_cast<double>(n) / total;
    (scaled[i] < 1.0 ? small : large).push_back(static_cast<int>(i));
  }
  while (!small.empty() && !large.empty()) {
    const int s = small.back(), l = large.back();
    small.pop_back();
    keep_probability_[static_cast<std::size_t>(s)] = scaled[static_cast<std::size_t>(s)];
    alias_[static_cast<std::size_t>(s)] = l;
    scaled[static_cast<std::size_t>(l)] -= 1.0 - scaled[static_cast<std::size_t>(s)];
    if (scaled[static_cast<std::size_t>(l)] < 1.0) {
      large.pop_back();
      small.push_back(l);
    }
  }
  // What is left is 1 up to rounding.
  for (int i : small) keep_probability_[static_cast<std::size_t>(i)] = 1.0, alias_[static_cast<std::size_t>(i)] = i;
  for (int i : large) keep_probability_[static_cast<std::size_t>(i)] = 1.0, alias_[static_cast<std::size_t>(i)] = i;
}

}  // namespace seqsim
