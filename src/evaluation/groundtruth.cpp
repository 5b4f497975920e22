#include "seqsim/evaluation/groundtruth.hpp"

#include <stdexcept>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cctype>
#include <utility>

#include "seqsim/core/error.hpp"
#include "seqsim/evaluation/hausdorff.hpp"
#include "seqsim/evaluation/rigid_registration.hpp"

namespace seqsim {
namespace {

/// Whether \p shorter is \p longer with some faces removed, the rest in the same order.
bool is_ordered_subset(const Faces& shorter, const Faces& longer) {
  Eigen::Index j = 0;
  for (Eigen::Index i = 0; i < shorter.rows(); ++i) {
    while (j < longer.rows() && longer.row(j) != shorter.row(i)) ++j;
    if (j == longer.rows()) return false;
    ++j;
  }
  return true;
}

/// Centred coordinates one contiguous column per axis, so that Kabsch's cross-covariance is
/// nine vectorised dot products.
using CentredPoints = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::ColMajor>;

/// H = sum_k a_k b_k^T of two centred #V by 3 sets.
Eigen::Matrix3d cross_covariance(const CentredPoints& A, const CentredPoints& B) {
  Eigen::Matrix3d H;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) H(r, c) = A.col(r).dot(B.col(c));
  return H;
}

bool faces_match_up_to_dropped(const Faces& a, const Faces& b) {
  if (a.rows() == b.rows()) return a == b;
  return a.rows() < b.rows() ? is_ordered_subset(a, b) : is_ordered_subset(b, a);
}

}  // namespace

double height_along(const Vertices& V, Axis up) {
  if (V.rows() == 0) return 0.0;
  const auto column = V.col(static_cast<Eigen::Index>(up));
  return column.maxCoeff() - column.minCoeff();
}

void require_shared_topology(const std::vector<TriangleSoup>& frames, const std::vector<std::string>& labels) {
  const auto name = [&](std::size_t k) { return "frame " + std::to_string(k) + " (" + labels.at(k) + ")"; };
  const std::string why = ": ground truth needs one mesh with per-vertex correspondence in every frame";
  for (std::size_t k = 1; k < frames.size(); ++k) {
    const TriangleSoup& first = frames.front();
    const TriangleSoup& frame = frames[k];
    if (frame.V.rows() != first.V.rows())
      throw InputError(labels[k], 0,
                       name(k) + " has " + std::to_string(frame.V.rows()) + " vertices but " + name(0) + " has " +
                           std::to_string(first.V.rows()) + why);
    if (!faces_match_up_to_dropped(frame.F, first.F))
      throw InputError(labels[k], 0,
                       name(k) + " has other faces than " + name(0) + " (" + std::to_string(frame.F.rows()) + " and " +
                           std::to_string(first.F.rows()) + " faces, not the same triangles)" + why);
  }
}

std::vector<double> registered_hausdorff_pairs(const std::vector<Vertices>& frames,
                                               const std::vector<std::pair<std::size_t, std::size_t>>& pairs) {
  const std::size_t n = frames.size();
  for (const Vertices& V : frames)
    if (V.rows() == 0 || V.rows() != frames.front().rows())
      throw NumericalError("registered Hausdorff distances need frames with the same, non-zero vertex count");
  for (const auto& [i, j] : pairs)
    if (i >= n || j >= n) throw std::out_of_range("registered_hausdorff_pairs: a pair names a frame out of range");

  // Per frame once: the KD-tree and clusters, and the centred points for the cross-covariances.
  const CorrespondingPointSets sets(frames);
  std::vector<Eigen::RowVector3d> centroids(n);
  std::vector<CentredPoints> centred(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t k) {
    centroids[k] = frames[k].colwise().mean();
    centred[k] = frames[k].rowwise() - centroids[k];
  });

  std::vector<double> distances(pairs.size(), 0.0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pairs.size()),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t p = range.begin(); p != range.end(); ++p) {
                        const auto [i, j] = pairs[p];
                        if (i == j) continue;
                        RigidTransform i_to_j;
                        i_to_j.rotation = nearest_rotation(cross_covariance(centred[i], centred[j]));
                        i_to_j.translation = centroids[j].transpose() - i_to_j.rotation * centroids[i].transpose();
                        distances[p] = sets.hausdorff_distance(i, j, i_to_j);
                      }
                    });
  return distances;
}

Eigen::MatrixXd registered_hausdorff_matrix(const std::vector<Vertices>& frames) {
  const std::size_t n = frames.size();
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  pairs.reserve(n * (n - 1) / 2);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) pairs.emplace_back(i, j);
  const std::vector<double> values = registered_hausdorff_pairs(frames, pairs);
  Eigen::MatrixXd distances = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const auto a = static_cast<Eigen::Index>(pairs[p].first), b = static_cast<Eigen::Index>(pairs[p].second);
    distances(a, b) = distances(b, a) = values[p];
  }
  return distances;
}

SimilarityMask truly_similar(const Eigen::MatrixXd& hausdorff, double threshold) {
  return hausdorff.array() < threshold;
}

}  // namespace seqsim
