#include "seqsim/sequences/skinning.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace seqsim {
namespace {

/// The joint itself, its parent and its children.
std::vector<int> closed_neighbourhood(int joint) {
  std::vector<int> neighbours{joint};
  if (parent_joint(static_cast<Joint>(joint)) >= 0) neighbours.push_back(parent_joint(static_cast<Joint>(joint)));
  for (int j = 0; j < joint_count; ++j)
    if (parent_joint(static_cast<Joint>(j)) == joint) neighbours.push_back(j);
  return neighbours;
}

}  // namespace

std::array<double, joint_count> joint_falloffs(const HumanoidModel& model, double falloff_fraction) {
  std::array<double, joint_count> radius_sum{}, count{};
  for (const BodyPart& part : model.parts) {
    radius_sum[static_cast<std::size_t>(index(part.joint))] += part.shape.radius_a + part.shape.radius_b;
    count[static_cast<std::size_t>(index(part.joint))] += 2.0;
  }
  std::array<double, joint_count> falloffs{};
  for (std::size_t j = 0; j < falloffs.size(); ++j)
    falloffs[j] = std::max(falloff_fraction * radius_sum[j] / std::max(count[j], 1.0), min_falloff_fraction * model.height);
  return falloffs;
}

SkinWeights skin_weights(const HumanoidModel& model, const Vertices& rest, double falloff_fraction) {
  std::array<std::vector<int>, joint_count> neighbourhoods;
  for (int j = 0; j < joint_count; ++j) neighbourhoods[static_cast<std::size_t>(j)] = closed_neighbourhood(j);
  const std::array<double, joint_count> falloffs = joint_falloffs(model, falloff_fraction);

  SkinWeights result;
  result.joints.setZero(rest.rows(), max_influences);
  result.weights.setZero(rest.rows(), max_influences);
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, rest.rows()), [&](const tbb::blocked_range<Eigen::Index>& r) {
    for (Eigen::Index v = r.begin(); v != r.end(); ++v) {
      const Eigen::Vector3d p = rest.row(v);
      std::array<double, joint_count> distance;
      for (int j = 0; j < joint_count; ++j) distance[j] = model.joint_distance(static_cast<Joint>(j), p);
      const double nearest = *std::min_element(distance.begin(), distance.end());
      std::array<double, joint_count> raw{};
      for (int j = 0; j < joint_count; ++j) {
        // Gate: how far the joint's skeletal neighbourhood is from being the nearest part. It is
        // 0 when the joint, its parent or a child is nearest, so both sides of a joint blend, and
        // grows across the body (left thigh versus right thigh), continuously in the position.
        double gap = std::numeric_limits<double>::infinity();
        for (const int n : neighbourhoods[static_cast<std::size_t>(j)])
          gap = std::min(gap, distance[static_cast<std::size_t>(n)] - nearest);
        const double d = std::max(distance[j], 0.0) / falloffs[j], g = gap / falloffs[j];
        raw[j] = std::exp(-d * d - g * g);
      }
      std::array<int, joint_count> order;
      std::iota(order.begin(), order.end(), 0);
      // Stable: equal weights keep joint order, so the result is fully determined.
      std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return raw[a] > raw[b]; });
      if (!(raw[order[0]] > 0.0)) {  // far outside every part the exponentials underflow
        raw.fill(0.0);
        order[0] = static_cast<int>(std::min_element(distance.begin(), distance.end()) - distance.begin());
        raw[order[0]] = 1.0;
      }
      double sum = 0.0;
      for (int k = 0; k < max_influences; ++k) sum += raw[order[k]];
      for (int k = 0; k < max_influences; ++k) {
        if (raw[order[k]] <= 0.0) break;
        result.joints(v, k) = order[k];
        result.weights(v, k) = raw[order[k]] / sum;
      }
    }
  });
  return result;
}

Vertices linear_blend_skinning(const Vertices& rest, const SkinWeights& weights,
                               const std::array<JointTransform, joint_count>& transforms) {
  assert(rest.rows() == weights.joints.rows());
  Vertices posed(rest.rows(), 3);
  for (Eigen::Index v = 0; v < rest.rows(); ++v) {
    const Eigen::Vector3d p = rest.row(v);
    Eigen::Vector3d q = Eigen::Vector3d::Zero();
    for (int k = 0; k < max_influences; ++k) {
      const double w = weights.weights(v, k);
      if (w == 0.0) break;
      q += w * transforms[static_cast<std::size_t>(weights.joints(v, k))](p);
    }
    posed.row(v) = q;
  }
  return posed;
}

}  // namespace seqsim
