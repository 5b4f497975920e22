#include "pipeline/proxy_index.hpp"

#include <hnswlib/hnswlib.h>

#include <algorithm>
#include <string>

#include "seqsim/core/error.hpp"

namespace seqsim {
namespace {

/// The graph's parameters: hnswlib's defaults for M, a construction breadth that keeps the
/// graph's own recall high, a fixed seed for the levels.
constexpr std::size_t graph_links = 16, graph_construction_breadth = 100, graph_seed = 100;

}  // namespace

struct ProxyIndex::Graph {
  std::size_t dimension = 0;
  std::unique_ptr<hnswlib::L2Space> space;
  std::unique_ptr<hnswlib::HierarchicalNSW<float>> hnsw;
  std::vector<float> buffer;

  const float* floats(const Eigen::VectorXd& proxy) {
    if (hnsw && static_cast<std::size_t>(proxy.size()) != dimension)
      throw NumericalError("approximate neighbour search: proxies of " + std::to_string(proxy.size()) + " and " +
                           std::to_string(dimension) + " values");
    buffer.assign(proxy.data(), proxy.data() + proxy.size());
    return buffer.data();
  }
};

ProxyIndex::ProxyIndex() : graph_(std::make_unique<Graph>()) {}
ProxyIndex::~ProxyIndex() = default;

void ProxyIndex::add(const Eigen::VectorXd& proxy, std::size_t row) {
  Graph& g = *graph_;
  if (!g.hnsw) {
    g.dimension = static_cast<std::size_t>(proxy.size());
    g.space = std::make_unique<hnswlib::L2Space>(g.dimension);
    g.hnsw = std::make_unique<hnswlib::HierarchicalNSW<float>>(g.space.get(), 1024, graph_links,
                                                               graph_construction_breadth, graph_seed);
  }
  const float* data = g.floats(proxy);
  if (g.hnsw->cur_element_count == g.hnsw->max_elements_) g.hnsw->resizeIndex(2 * g.hnsw->max_elements_);
  g.hnsw->addPoint(data, static_cast<hnswlib::labeltype>(row));
}

std::vector<std::size_t> ProxyIndex::nearest(const Eigen::VectorXd& proxy, std::size_t k) {
  Graph& g = *graph_;
  std::vector<std::size_t> rows;
  if (!g.hnsw || g.hnsw->cur_element_count == 0) return rows;
  k = std::min(k, static_cast<std::size_t>(g.hnsw->cur_element_count));
  g.hnsw->setEf(std::max<std::size_t>(2 * k, 64));
  auto found = g.hnsw->searchKnn(g.floats(proxy), k);
  for (; !found.empty(); found.pop()) rows.push_back(static_cast<std::size_t>(found.top().second));
  std::sort(rows.begin(), rows.end());
  return rows;
}

}  // namespace seqsim
