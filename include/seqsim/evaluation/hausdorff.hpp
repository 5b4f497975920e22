#pragma once
/// \file
/// Exact symmetric Hausdorff distance between point sets, with KD-trees (nanoflann).
///
/// D_H(X, Y) = max{ max_{y in Y} min_{x in X} d(x, y), max_{x in X} min_{y in Y} d(x, y) }
/// (Huang et al., "Shape similarity for 3D video sequences of people", section 4.1, after
/// Aspert et al., "MESH: measuring errors between surfaces using the Hausdorff distance").
///
/// A directed pass only needs the nearest neighbour of a query point when that point could
/// raise the running maximum: a search stops as soon as it finds a point no farther than the
/// maximum, and with a correspondence the corresponding point bounds the search radius and
/// lets most points be skipped unsearched. Every value that enters the result is a true
/// nearest-neighbour distance, so the result is exact, not approximate.

#include <memory>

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
  /// Squared distance from \p query to its nearest point. \pre a non-empty set.
  double nearest_squared_distance(const Eigen::Vector3d& query) const;

  /// The nanoflann tree stays inside the library (nanoflann is a private dependency).
  struct Impl;

 private:
  friend double hausdorff_distance(const PointCloudIndex& X, const PointCloudIndex& Y);
  friend double corresponding_hausdorff_distance(const PointCloudIndex& source, const PointCloudIndex& target,
                                                 const RigidTransform& source_to_target);
  std::unique_ptr<Impl> impl_;
};

/// Exact symmetric Hausdorff distance between two point sets (#V by 3 each, any sizes).
/// \throw NumericalError when either set is empty.
double hausdorff_distance(const Vertices& X, const Vertices& Y);

/// The same over prebuilt indices, for many pairs over the same sets.
double hausdorff_distance(const PointCloudIndex& X, const PointCloudIndex& Y);

/// Exact symmetric Hausdorff distance between \p source moved by \p source_to_target and
/// \p target, where row i of both sets correspond (same #V). Queries are moved into the other
/// set's own coordinates, so neither tree is rebuilt; |T(x_i) - y_i| bounds the nearest
/// neighbour of x_i and skips every point that cannot raise the maximum.
/// \throw NumericalError when the sets are empty or differ in size.
double corresponding_hausdorff_distance(const PointCloudIndex& source, const PointCloudIndex& target,
                                        const RigidTransform& source_to_target);

/// O(|X| |Y|) reference implementation of hausdorff_distance, for tests.
double hausdorff_distance_brute_force(const Vertices& X, const Vertices& Y);

}  // namespace seqsim
