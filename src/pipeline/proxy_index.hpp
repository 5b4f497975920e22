#pragma once
// The approximate neighbour search's graph (NearestNeighborSearch, --neighbors-approximate): the
// proxies of the described rows in a hierarchical navigable small-world graph under L2 (hnswlib).
// Its own translation unit, so that hnswlib stays out of every other one; the address sanitizer
// build leaves it uninstrumented (src/pipeline/CMakeLists.txt says why).

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <vector>

namespace seqsim {

class ProxyIndex {
 public:
  ProxyIndex();
  ~ProxyIndex();
  ProxyIndex(const ProxyIndex&) = delete;
  ProxyIndex& operator=(const ProxyIndex&) = delete;

  /// Adds row \p row's proxy (float32 in the graph). \throw NumericalError when its length is not
  /// that of the proxies before it.
  void add(const Eigen::VectorXd& proxy, std::size_t row);
  /// The rows of the \p k nearest proxies (fewer when the graph holds fewer), in increasing row order.
  std::vector<std::size_t> nearest(const Eigen::VectorXd& proxy, std::size_t k);

 private:
  struct Graph;
  std::unique_ptr<Graph> graph_;
};

}  // namespace seqsim
