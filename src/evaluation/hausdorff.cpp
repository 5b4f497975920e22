#include "seqsim/evaluation/hausdorff.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <utility>

#include "seqsim/core/error.hpp"

#include "geometry/vertex_kdtree.hpp"

namespace seqsim {
namespace {

using Tree = VertexTree;

/// The same arithmetic, in the same order, as nanoflann's L2_Simple_Adaptor::evalMetric, so a
/// bound computed here compares exactly with the distances the tree reports.
inline double squared_distance(const double* a, const double* b) {
  double result = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double diff = a[k] - b[k];
    result += diff * diff;
  }
  return result;
}

/// nanoflann result set for one query that only matters if its nearest neighbour lies farther
/// than `enough`: the search radius starts at a known upper bound (an actual distance to a set
/// point, or infinity) and the search stops as soon as a point within `enough` turns up.
class NearestBeyond {
 public:
  NearestBeyond(double upper_bound, double enough) : best_(upper_bound), enough_(enough) {}
  std::size_t size() const { return 1; }
  bool full() const { return true; }
  double worstDist() const { return best_; }
  bool addPoint(double dist, std::size_t) {
    // nanoflann compares a whole leaf against the worst distance read before the leaf.
    if (dist < best_) best_ = dist;
    return best_ > enough_;
  }
  double best() const { return best_; }

 private:
  double best_;
  double enough_;
};

/// max(max_squared, squared nearest distance of the query) without searching further than
/// needed: an exact value whenever it exceeds max_squared.
inline double raise_by_query(const Tree& tree, const double* query, double upper_bound, double max_squared) {
  NearestBeyond result(upper_bound, max_squared);
  tree.findNeighbors(result, query, nanoflann::SearchParams());
  return std::max(max_squared, result.best());
}

double raise_to_directed_hausdorff(const Tree& tree, const Vertices& queries, double max_squared) {
  const double no_bound = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < queries.rows(); ++i)
    max_squared = raise_by_query(tree, queries.row(i).data(), no_bound, max_squared);
  return max_squared;
}

void require_non_empty(const Vertices& X, const Vertices& Y) {
  if (X.rows() == 0 || Y.rows() == 0) throw NumericalError("Hausdorff distance of an empty point set");
}

/// Reorders rows [begin, end) of \p order so that consecutive runs of at most \p max_size rows
/// are compact in \p V: recursive median splits along the longest side of the bounding box.
/// Appends the start of each run to \p starts. Ties are broken by row, for a fixed result.
void split_into_clusters(const Vertices& V, std::vector<Eigen::Index>& order, std::size_t begin, std::size_t end,
                         Eigen::Index max_size, std::vector<Eigen::Index>& starts) {
  if (static_cast<Eigen::Index>(end - begin) <= max_size) {
    starts.push_back(static_cast<Eigen::Index>(begin));
    return;
  }
  Eigen::RowVector3d low = V.row(order[begin]), high = low;
  for (std::size_t k = begin + 1; k < end; ++k) {
    low = low.cwiseMin(V.row(order[k]));
    high = high.cwiseMax(V.row(order[k]));
  }
  Eigen::Index axis = 0;
  (high - low).maxCoeff(&axis);
  const std::size_t middle = begin + (end - begin) / 2;
  std::nth_element(order.begin() + static_cast<std::ptrdiff_t>(begin),
                   order.begin() + static_cast<std::ptrdiff_t>(middle),
                   order.begin() + static_cast<std::ptrdiff_t>(end), [&](Eigen::Index a, Eigen::Index b) {
                     const double va = V(a, axis), vb = V(b, axis);
                     return va < vb || (va == vb && a < b);
                   });
  split_into_clusters(V, order, begin, middle, max_size, starts);
  split_into_clusters(V, order, middle, end, max_size, starts);
}

using ClusterCentroids = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

}  // namespace

struct PointCloudIndex::Impl {
  explicit Impl(Vertices p) : points(std::move(p)), adaptor{&points}, tree(3, adaptor) {}
  Vertices points;
  VerticesAdaptor adaptor;
  Tree tree;
};

PointCloudIndex::PointCloudIndex(Vertices points) : impl_(std::make_unique<Impl>(std::move(points))) {}
PointCloudIndex::~PointCloudIndex() = default;
PointCloudIndex::PointCloudIndex(PointCloudIndex&&) noexcept = default;
PointCloudIndex& PointCloudIndex::operator=(PointCloudIndex&&) noexcept = default;

const Vertices& PointCloudIndex::points() const { return impl_->points; }

double PointCloudIndex::nearest_squared_distance(const Eigen::Vector3d& query) const {
  if (impl_->points.rows() == 0) throw NumericalError("nearest neighbour in an empty point set");
  return raise_by_query(impl_->tree, query.data(), std::numeric_limits<double>::infinity(), 0.0);
}

double hausdorff_distance(const PointCloudIndex& X, const PointCloudIndex& Y) {
  require_non_empty(X.points(), Y.points());
  const double max_squared = raise_to_directed_hausdorff(Y.impl_->tree, X.points(), 0.0);
  return std::sqrt(raise_to_directed_hausdorff(X.impl_->tree, Y.points(), max_squared));
}

double hausdorff_distance(const Vertices& X, const Vertices& Y) {
  require_non_empty(X, Y);
  return hausdorff_distance(PointCloudIndex(X), PointCloudIndex(Y));
}

struct CorrespondingPointSets::Impl {
  /// Cluster c holds the (permuted) rows [cluster_start[c], cluster_start[c + 1]).
  std::vector<Eigen::Index> cluster_start;
  /// Every set with its rows permuted into cluster order (the same permutation for all sets,
  /// so the correspondence holds), each with its tree.
  std::vector<PointCloudIndex> sets;
  std::vector<ClusterCentroids> centroids;  ///< per set: clusters x 3
  std::vector<Eigen::VectorXd> radii;       ///< per set: largest distance of a row from its centroid
  std::vector<double> magnitude;            ///< per set: largest absolute coordinate
};

CorrespondingPointSets::CorrespondingPointSets(const std::vector<Vertices>& sets) : impl_(std::make_unique<Impl>()) {
  if (sets.empty() || sets.front().rows() == 0)
    throw NumericalError("corresponding point sets: need at least one non-empty set");
  for (const Vertices& V : sets)
    if (V.rows() != sets.front().rows())
      throw NumericalError("corresponding point sets differ in size: " + std::to_string(sets.front().rows()) + " and " +
                           std::to_string(V.rows()) + " points");
  Impl& m = *impl_;
  std::vector<Eigen::Index> order(static_cast<std::size_t>(sets.front().rows()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  split_into_clusters(sets.front(), order, 0, order.size(), cluster_size, m.cluster_start);
  m.cluster_start.push_back(static_cast<Eigen::Index>(order.size()));
  const Eigen::Index clusters = static_cast<Eigen::Index>(m.cluster_start.size()) - 1;

  const std::size_t n = sets.size();
  m.sets.reserve(n);
  for (std::size_t k = 0; k < n; ++k) m.sets.emplace_back(Vertices());
  m.centroids.resize(n);
  m.radii.resize(n);
  m.magnitude.resize(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t k) {
    Vertices permuted(sets[k].rows(), 3);
    for (std::size_t r = 0; r < order.size(); ++r) permuted.row(static_cast<Eigen::Index>(r)) = sets[k].row(order[r]);
    ClusterCentroids centroids(clusters, 3);
    Eigen::VectorXd radii(clusters);
    for (Eigen::Index c = 0; c < clusters; ++c) {
      const auto rows = permuted.middleRows(m.cluster_start[c], m.cluster_start[c + 1] - m.cluster_start[c]);
      centroids.row(c) = rows.colwise().mean();
      radii(c) = std::sqrt((rows.rowwise() - centroids.row(c)).rowwise().squaredNorm().maxCoeff());
    }
    m.magnitude[k] = permuted.cwiseAbs().maxCoeff();
    m.centroids[k] = std::move(centroids);
    m.radii[k] = std::move(radii);
    m.sets[k] = PointCloudIndex(std::move(permuted));
  });
}

CorrespondingPointSets::~CorrespondingPointSets() = default;
CorrespondingPointSets::CorrespondingPointSets(CorrespondingPointSets&&) noexcept = default;
CorrespondingPointSets& CorrespondingPointSets::operator=(CorrespondingPointSets&&) noexcept = default;

std::size_t CorrespondingPointSets::size() const { return impl_->sets.size(); }

double CorrespondingPointSets::hausdorff_distance(std::size_t a, std::size_t b, const RigidTransform& a_to_b) const {
  const Impl& m = *impl_;
  const Eigen::Index clusters = static_cast<Eigen::Index>(m.cluster_start.size()) - 1;
  // Bounds of every row's residual |T(a_i) - b_i| per cluster, inflated far beyond the rounding
  // of the few operations behind them, so a skipped cluster is certain not to matter.
  const double slack = 1e-9 * (m.magnitude[a] + m.magnitude[b] + a_to_b.translation.norm());
  thread_local std::vector<std::pair<double, Eigen::Index>> by_bound;
  by_bound.resize(static_cast<std::size_t>(clusters));
  for (Eigen::Index c = 0; c < clusters; ++c) {
    const Eigen::Vector3d moved = a_to_b.apply(m.centroids[a].row(c).transpose());
    const double offset = std::sqrt(squared_distance(moved.data(), m.centroids[b].row(c).data()));
    by_bound[static_cast<std::size_t>(c)] = {m.radii[a](c) + m.radii[b](c) + offset + slack, c};
  }
  std::sort(by_bound.begin(), by_bound.end(), [](const auto& x, const auto& y) {
    return x.first > y.first || (x.first == y.first && x.second < y.second);
  });

  // One direction: queries T(p_i) searched among `target`, |T(p_i) - target_i| their bound.
  // The rigid motion preserves residuals, so the cluster bounds serve both directions.
  const auto raise = [&](std::size_t query_set, std::size_t target_set, const RigidTransform& T, double max_squared) {
    const Vertices& queries = m.sets[query_set].points();
    const Vertices& targets = m.sets[target_set].points();
    const Tree& tree = m.sets[target_set].impl_->tree;
    for (const auto& [cluster_bound, c] : by_bound) {
      if (cluster_bound * cluster_bound <= max_squared) break;  // nor can any later cluster
      // A target point within sqrt(max) - radius of the moved centroid is within sqrt(max) of
      // every point of the cluster: one search settles the whole cluster.
      const double reach = std::sqrt(max_squared) - m.radii[query_set](c) - slack;
      if (reach > 0.0) {
        const Eigen::Vector3d centroid = T.apply(m.centroids[query_set].row(c).transpose());
        const double reach_squared = reach * reach;
        NearestBeyond within(std::nextafter(reach_squared, std::numeric_limits<double>::infinity()), reach_squared);
        tree.findNeighbors(within, centroid.data(), nanoflann::SearchParams());
        if (within.best() <= reach_squared) continue;
      }
      for (Eigen::Index i = m.cluster_start[c]; i < m.cluster_start[c + 1]; ++i) {
        const Eigen::Vector3d q = T.apply(queries.row(i).transpose());
        const double bound = squared_distance(q.data(), targets.row(i).data());
        if (bound > max_squared) max_squared = raise_by_query(tree, q.data(), bound, max_squared);
      }
    }
    return max_squared;
  };
  const double max_squared = raise(a, b, a_to_b, 0.0);
  return std::sqrt(raise(b, a, a_to_b.inverse(), max_squared));
}

double corresponding_hausdorff_distance(const Vertices& source, const Vertices& target,
                                        const RigidTransform& source_to_target) {
  require_non_empty(source, target);
  return CorrespondingPointSets({source, target}).hausdorff_distance(0, 1, source_to_target);
}

double hausdorff_distance_brute_force(const Vertices& X, const Vertices& Y) {
  require_non_empty(X, Y);
  const auto directed = [](const Vertices& from, const Vertices& to) {
    double max_squared = 0.0;
    for (Eigen::Index i = 0; i < from.rows(); ++i) {
      double nearest = std::numeric_limits<double>::infinity();
      for (Eigen::Index j = 0; j < to.rows(); ++j)
        nearest = std::min(nearest, squared_distance(from.row(i).data(), to.row(j).data()));
      max_squared = std::max(max_squared, nearest);
    }
    return max_squared;
  };
  return std::sqrt(std::max(directed(X, Y), directed(Y, X)));
}

}  // namespace seqsim
