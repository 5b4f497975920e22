#pragma once
/// \file
/// A nanoflann k-d tree over the rows of a vertex matrix (#V x 3), for nearest-vertex queries.

#include <cstddef>
#include <nanoflann.hpp>

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

/// nanoflann's dataset interface over \p points; the matrix must outlive the tree.
struct VerticesAdaptor {
  const Vertices* points;
  std::size_t kdtree_get_point_count() const { return static_cast<std::size_t>(points->rows()); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return (*points)(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(dim));
  }
  template <class BoundingBox>
  bool kdtree_get_bbox(BoundingBox&) const {
    return false;  // let nanoflann compute the bounding box
  }
};

/// Squared-L2 k-d tree over vertex rows (indices are row numbers).
using VertexTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, VerticesAdaptor>,
                                                       VerticesAdaptor, 3, std::size_t>;

}  // namespace seqsim
