#pragma once
/// \file
/// Linear-blend skinning of the humanoid's rest mesh: per-vertex joint weights from the
/// distance to each joint's body parts, and posing by blending the joints' rigid transforms.

#include <Eigen/Core>
#include <array>

#include "seqsim/geometry/triangle_soup.hpp"
#include "seqsim/sequences/humanoid.hpp"
#include "seqsim/sequences/skeleton.hpp"

namespace seqsim {

/// Most joints that move one vertex (the usual real-time skinning budget).
inline constexpr int max_influences = 4;

/// #V by 4 joint indices and weights; each row's weights are non-negative, sum to one and are
/// sorted by decreasing weight, unused slots have weight 0 (and joint index 0).
struct SkinWeights {
  Eigen::Matrix<int, Eigen::Dynamic, max_influences, Eigen::RowMajor> joints;
  Eigen::Matrix<double, Eigen::Dynamic, max_influences, Eigen::RowMajor> weights;
};

/// Blend width of a joint as a fraction of the mean radius of its parts: thick parts (the trunk)
/// bend over a wide band, thin ones over a narrow band, and the thigh's big hip sphere does not
/// drag the waist along.
inline constexpr double default_falloff_fraction = 0.3;
/// Lower bound of every blend width as a fraction of the body height (0.85 cm for 1.70 m), so
/// that even the thin wrist bends over more than a hairline.
inline constexpr double min_falloff_fraction = 0.005;

/// Per-joint blend widths: falloff_fraction times the mean part radius, at least
/// min_falloff_fraction times the height.
std::array<double, joint_count> joint_falloffs(const HumanoidModel& model, double falloff_fraction);

/// Weights of the vertices \p rest (#V by 3, the rest-pose skin of \p model). With d_j >= 0 the
/// distance from the vertex to the parts joint j moves (0 inside them), g_j how much farther
/// the nearest part of j's skeletal neighbourhood (j, its parent, its children) is than the
/// nearest part overall, and s_j the joint's blend width, the raw weight is
/// exp(-(d_j^2 + g_j^2) / s_j^2): a vertex follows the part it lies on and blends with the
/// neighbouring part across a joint, while parts that are close in space but not in the
/// skeleton (the two thighs, an arm and the flank) do not mix. Both terms are continuous in the
/// position, so neighbouring vertices get similar weights. The four largest weights are kept
/// and normalised.
SkinWeights skin_weights(const HumanoidModel& model, const Vertices& rest,
                         double falloff_fraction = default_falloff_fraction);

/// Posed positions: v' = sum_k w_k (R_k v + t_k) over the vertex's influences.
/// \pre rest.rows() == weights.joints.rows().
Vertices linear_blend_skinning(const Vertices& rest, const SkinWeights& weights,
                               const std::array<JointTransform, joint_count>& transforms);

}  // namespace seqsim
