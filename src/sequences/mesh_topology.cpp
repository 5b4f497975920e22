#include "seqsim/sequences/mesh_topology.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

namespace seqsim {
namespace {

/// Union-find over vertex indices with path halving.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  std::size_t find(std::size_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(std::size_t a, std::size_t b) {
    a = find(a), b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<std::size_t> parent_;
};

std::uint64_t edge_key(int from, int to) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(from)) << 32) | static_cast<std::uint32_t>(to);
}

DisjointSets vertex_components(const TriangleSoup& mesh) {
  DisjointSets sets(static_cast<std::size_t>(mesh.V.rows()));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    sets.unite(mesh.F(f, 0), mesh.F(f, 1));
    sets.unite(mesh.F(f, 0), mesh.F(f, 2));
  }
  return sets;
}

}  // namespace

ManifoldReport check_closed_manifold(const TriangleSoup& mesh) {
  ManifoldReport report;
  const auto vertex_count = static_cast<std::size_t>(mesh.V.rows());
  std::vector<std::uint64_t> directed;
  directed.reserve(static_cast<std::size_t>(mesh.F.rows()) * 3);
  std::vector<int> faces_per_vertex(vertex_count, 0);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
    if (a == b || b == c || c == a) {
      ++report.degenerate_faces;
      continue;
    }
    for (int corner = 0; corner < 3; ++corner) {
      directed.push_back(edge_key(mesh.F(f, corner), mesh.F(f, (corner + 1) % 3)));
      ++faces_per_vertex[static_cast<std::size_t>(mesh.F(f, corner))];
    }
  }
  std::sort(directed.begin(), directed.end());
  for (std::size_t i = 1; i < directed.size(); ++i) report.repeated_directed_edges += directed[i] == directed[i - 1];

  // Undirected edges: a closed manifold uses each one exactly twice.
  std::vector<std::uint64_t> undirected(directed.size());
  std::transform(directed.begin(), directed.end(), undirected.begin(), [](std::uint64_t key) {
    const auto from = static_cast<int>(key >> 32), to = static_cast<int>(key & 0xffffffffu);
    return edge_key(std::min(from, to), std::max(from, to));
  });
  std::sort(undirected.begin(), undirected.end());
  std::size_t edge_count = 0;
  for (std::size_t i = 0; i < undirected.size();) {
    std::size_t j = i;
    while (j < undirected.size() && undirected[j] == undirected[i]) ++j;
    report.open_or_shared_edges += (j - i) != 2;
    ++edge_count;
    i = j;
  }

  // Vertex fans: around vertex v, each face (v, a, b) links a to b; on a manifold these links
  // form exactly one cycle. Count the cycles by walking them.
  std::vector<std::size_t> first(vertex_count + 1, 0);
  for (std::size_t v = 0; v < vertex_count; ++v) first[v + 1] = first[v] + faces_per_vertex[v];
  std::vector<std::pair<int, int>> links(first.back());
  std::vector<std::size_t> fill(first.begin(), first.end() - 1);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
    if (a == b || b == c || c == a) continue;
    for (int corner = 0; corner < 3; ++corner) {
      const auto v = static_cast<std::size_t>(mesh.F(f, corner));
      links[fill[v]++] = {mesh.F(f, (corner + 1) % 3), mesh.F(f, (corner + 2) % 3)};
    }
  }
  std::size_t referenced = 0;
  for (std::size_t v = 0; v < vertex_count; ++v) {
    if (faces_per_vertex[v] == 0) continue;
    ++referenced;
    auto begin = links.begin() + static_cast<std::ptrdiff_t>(first[v]);
    auto end = links.begin() + static_cast<std::ptrdiff_t>(first[v + 1]);
    std::sort(begin, end);
    std::vector<char> visited(static_cast<std::size_t>(end - begin), 0);
    std::size_t cycles = 0;
    bool broken = false;
    for (std::size_t start = 0; start < visited.size() && !broken; ++start) {
      if (visited[start]) continue;
      ++cycles;
      std::size_t at = start;
      while (!visited[at]) {
        visited[at] = 1;
        const int next = (begin + static_cast<std::ptrdiff_t>(at))->second;
        const auto found = std::lower_bound(begin, end, std::make_pair(next, -1));
        if (found == end || found->first != next) {
          broken = true;  // an open fan: the boundary edge is already counted above
          break;
        }
        at = static_cast<std::size_t>(found - begin);
      }
    }
    report.non_manifold_vertices += !broken && cycles > 1;
  }
  report.unreferenced_vertices = vertex_count - referenced;

  DisjointSets sets = vertex_components(mesh);
  for (std::size_t v = 0; v < vertex_count; ++v) report.components += faces_per_vertex[v] > 0 && sets.find(v) == v;
  report.euler_characteristic = static_cast<long>(referenced) - static_cast<long>(edge_count) +
                                static_cast<long>(mesh.F.rows() - static_cast<Eigen::Index>(report.degenerate_faces));
  return report;
}

TriangleSoup largest_component(const TriangleSoup& mesh) {
  const auto vertex_count = static_cast<std::size_t>(mesh.V.rows());
  DisjointSets sets = vertex_components(mesh);
  std::vector<std::size_t> faces_per_root(vertex_count, 0);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) ++faces_per_root[sets.find(mesh.F(f, 0))];
  const std::size_t largest = static_cast<std::size_t>(
      std::max_element(faces_per_root.begin(), faces_per_root.end()) - faces_per_root.begin());

  std::vector<int> new_index(vertex_count, -1);
  Eigen::Index kept_faces = 0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    if (sets.find(mesh.F(f, 0)) == largest) {
      ++kept_faces;
      for (int corner = 0; corner < 3; ++corner) new_index[mesh.F(f, corner)] = 0;
    }
  int next = 0;
  for (int& index : new_index)
    if (index == 0) index = next++;

  TriangleSoup result;
  result.V.resize(next, 3);
  for (std::size_t v = 0; v < vertex_count; ++v)
    if (new_index[v] >= 0) result.V.row(new_index[v]) = mesh.V.row(static_cast<Eigen::Index>(v));
  result.F.resize(kept_faces, 3);
  Eigen::Index row = 0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    if (sets.find(mesh.F(f, 0)) == largest) {
      for (int corner = 0; corner < 3; ++corner) result.F(row, corner) = new_index[mesh.F(f, corner)];
      ++row;
    }
  return result;
}

}  // namespace seqsim
