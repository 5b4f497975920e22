#pragma once
/// \file
/// Exact symmetric Hausdorff distance between point sets, with KD-trees (nanoflann).
///
/// D_H(X, Y) = max{ max_{y in Y} min_{x in X} d(x, y), max_{x in X} min_{y in Y} d(x, y) }
/// (Huang et al., "Shape similarity for 3D video sequences of people", section 4.1, after
/// Aspert et al., "MESH: measuring errors between surfaces using the Hausdorff distance").
///
/// A query point only matters when it could raise the running maximum: its search stops as
/// soon as a point no farther than the maximum turns up. With a correspondence, |T(x_i) - y_i|
/// bounds the nearest neighbour of x_i, so points (and whole clusters of points) whose bound
/// does not exceed the maximum are skipped unsearched. Every value that enters the result is a
/// true nearest-neighbour distance: the result is exact, not approximate.

#include <cstddef>
#include <memory>
#include <vector>

#include "seqsim/evaluation/rigid_registration.hpp"
#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

/// A KD-tree over a fixed point set, built once and queried many times (thread-safe queries).
class PointCloudIndex {
 public:
  /// Builds the tree over \p points (#V by 3, may be empty).
  explicit PointCloudIndex(Vertices points);
  ~PointCloudIndex();
  PointCloudIndex(PointCloudIndex&&) noexcept;
  PointCloudIndex& operator=(PointCloudIndex&&) noexcept;

  const Vertices& points() const;
  /// Squared distance from \p query to its nearest point. \throw NumericalError for an empty set.
  double nearest_squared_distance(const Eigen::Vector3d& query) const;

  /// The nanoflann tree stays inside the library (nanoflann is a private dependency).
  struct Impl;

 private:
  friend double hausdorff_distance(const PointCloudIndex& X, const PointCloudIndex& Y);
  friend class CorrespondingPointSets;
  std::unique_ptr<Impl> impl_;
};

/// Exact symmetric Hausdorff distance between two point sets (#V by 3 each, any sizes).
/// \throw NumericalError when either set is empty.
double hausdorff_distance(const Vertices& X, const Vertices& Y);

/// The same over prebuilt indices, for many pairs over the same sets.
double hausdorff_distance(const PointCloudIndex& X, const PointCloudIndex& Y);

/// Point sets with per-point correspondence (row i is the same surface point in every set, as in
/// the frames of one animated mesh), prepared once for many exact Hausdorff distances between
/// rigidly aligned pairs: one KD-tree per set, and the rows grouped into small clusters that are
/// compact in the first set, with each cluster's centroid and radius per set. For a pair, a
/// cluster whose residual bound rho_a + rho_b + |T(c_a) - c_b| does not exceed the running
/// maximum is skipped whole; clusters go in decreasing bound, so the pass ends at the first
/// such cluster.
class CorrespondingPointSets {
 public:
  /// \p sets: #V by 3 each, the same #V > 0. Builds in parallel. \throw NumericalError otherwise.
  explicit CorrespondingPointSets(const std::vector<Vertices>& sets);
  ~CorrespondingPointSets();
  CorrespondingPointSets(CorrespondingPointSets&&) noexcept;
  CorrespondingPointSets& operator=(CorrespondingPointSets&&) noexcept;

  std::size_t size() const;
  /// D_H(T(set a), set b) with T = \p a_to_b, measured without moving any tree: queries are
  /// moved into the coordinates of the set they are searched in. Thread-safe.
  double hausdorff_distance(std::size_t a, std::size_t b, const RigidTransform& a_to_b) const;

  /// Rows per cluster: small enough for tight radii, large enough that the clusters'
  /// bookkeeping stays far below the per-point work it saves.
  static constexpr Eigen::Index cluster_size = 32;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One-off form: D_H(T(source), target) for corresponding sets (same #V > 0).
/// \throw NumericalError when the sets are empty or differ in size.
double corresponding_hausdorff_distance(const Vertices& source, const Vertices& target,
                                        const RigidTransform& source_to_target);

/// O(|X| |Y|) reference implementation of hausdorff_distance, for tests.
double hausdorff_distance_brute_force(const Vertices& X, const Vertices& Y);

}  // namespace seqsim
