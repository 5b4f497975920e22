#pragma once
/// \file
/// Ground-truth similarity of the frames of one animated mesh (per-vertex correspondence):
/// rigid registration through the correspondence, then the symmetric Hausdorff distance
/// between the vertex sets; a pair is truly similar below a threshold (Huang et al., "Shape
/// similarity for 3D video sequences of people", section 4.1: 10 cm for a 170 cm character).

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "seqsim/core/axis.hpp"
#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

/// N x N truly-similar flags.
using SimilarityMask = Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic>;

/// The paper's threshold as a fraction of the character's height: 10 cm / 170 cm.
constexpr double default_similarity_ratio = 10.0 / 170.0;

/// Extent of the vertices along \p up (max - min of that coordinate); 0 for no vertices.
double height_along(const Vertices& V, Axis up);

/// Checks that every frame has frame 0's vertex count and faces, so vertex i is the same
/// surface point in every frame. Faces may differ only by faces missing from one of the two
/// lists (order kept): the mesh reader drops faces that are degenerate in one pose.
/// \p labels name the frames in messages (paths; same size as \p frames).
/// \throw InputError naming both frames and what differs.
void require_shared_topology(const std::vector<TriangleSoup>& frames, const std::vector<std::string>& labels);

/// N x N symmetric matrix of D_H(T_ij(V_i), V_j), T_ij the least-squares rigid transform of
/// frame i onto frame j through the correspondence (kabsch), D_H the exact Hausdorff distance
/// of the vertex sets (CorrespondingPointSets: one KD-tree per frame, built once); pairs run in
/// parallel (TBB) and each pair's value is computed serially, so the matrix does not depend on
/// the thread count. \p frames: N matrices #V by 3 with the same #V.
/// \throw NumericalError when the frames differ in vertex count or have none.
Eigen::MatrixXd registered_hausdorff_matrix(const std::vector<Vertices>& frames);

/// The same distances for the given pairs (i, j) of frames only, in their order (0 for i == j):
/// what a sampled evaluation needs. \throw NumericalError as the matrix; std::out_of_range for a
/// frame index out of range.
std::vector<double> registered_hausdorff_pairs(const std::vector<Vertices>& frames,
                                               const std::vector<std::pair<std::size_t, std::size_t>>& pairs);

/// Pairs whose distance falls below \p threshold (strictly, as in the paper).
SimilarityMask truly_similar(const Eigen::MatrixXd& hausdorff, double threshold);

}  // namespace seqsim
