#include "seqsim/geometry/mesh_repair.hpp"

#include <algorithm>
#include <array>
#include <vector>

namespace seqsim {
namespace {

struct DirectedEdge {
  int from = 0;
  int to = 0;
};

/// The edges of exactly one face, each in the direction its face runs along it, sorted.
std::vector<DirectedEdge> boundary_edges(const Faces& F) {
  struct Entry {
    int low, high, from, to;
  };
  std::vector<Entry> edges;
  edges.reserve(static_cast<std::size_t>(F.rows()) * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = F(f, c), b = F(f, (c + 1) % 3);
      if (a == b) continue;
      edges.push_back({std::min(a, b), std::max(a, b), a, b});
    }
  std::sort(edges.begin(), edges.end(), [](const Entry& x, const Entry& y) {
    return x.low != y.low ? x.low < y.low : x.high < y.high;
  });
  std::vector<DirectedEdge> boundary;
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j].low == edges[i].low && edges[j].high == edges[i].high) ++j;
    if (j == i + 1) boundary.push_back({edges[i].from, edges[i].to});
    i = j;
  }
  std::sort(boundary.begin(), boundary.end(),
            [](const DirectedEdge& x, const DirectedEdge& y) { return x.from != y.from ? x.from < y.from : x.to < y.to; });
  return boundary;
}

}  // namespace

MeshRepairReport fill_holes(TriangleSoup& mesh, int max_hole_edges) {
  MeshRepairReport report;
  const std::vector<DirectedEdge> boundary = boundary_edges(mesh.F);
  if (boundary.empty()) return report;
  // Outgoing boundary edges of each vertex: boundary is sorted by `from`, so each vertex's run
  // starts at first[v].
  const Eigen::Index n = mesh.V.rows();
  std::vector<std::size_t> first(static_cast<std::size_t>(n) + 1, 0);
  for (const DirectedEdge& e : boundary) ++first[static_cast<std::size_t>(e.from) + 1];
  for (std::size_t v = 0; v < static_cast<std::size_t>(n); ++v) first[v + 1] += first[v];
  std::vector<char> used(boundary.size(), 0);
  const auto next_unused = [&](int vertex) -> long {
    for (std::size_t i = first[static_cast<std::size_t>(vertex)]; i < first[static_cast<std::size_t>(vertex) + 1]; ++i)
      if (!used[i]) return static_cast<long>(i);
    return -1;
  };

  std::vector<Eigen::RowVector3d> new_vertices;
  std::vector<std::array<int, 3>> new_faces;
  std::vector<int> loop;
  for (std::size_t start = 0; start < boundary.size(); ++start) {
    if (used[start]) continue;
    used[start] = 1;
    loop.assign(1, boundary[start].from);
    int current = boundary[start].to;
    bool closed = true;
    while (current != boundary[start].from) {
      loop.push_back(current);
      const long next = next_unused(current);
      if (next < 0) {
        closed = false;  // the chain ends: its faces disagree in orientation
        break;
      }
      used[static_cast<std::size_t>(next)] = 1;
      current = boundary[static_cast<std::size_t>(next)].to;
    }
    const int edges = static_cast<int>(loop.size());
    if (!closed || edges > max_hole_edges) {
      ++report.holes_left_open;
      continue;
    }
    ++report.holes_filled;
    // The loop runs v0 -> v1 -> ... -> v0 along its faces; the fill runs against it.
    if (edges == 3) {
      new_faces.push_back({loop[0], loop[2], loop[1]});
      continue;
    }
    Eigen::RowVector3d centre = Eigen::RowVector3d::Zero();
    double length = 0.0;
    for (int i = 0; i < edges; ++i) {
      const Eigen::RowVector3d a = mesh.V.row(loop[static_cast<std::size_t>(i)]);
      const Eigen::RowVector3d b = mesh.V.row(loop[static_cast<std::size_t>((i + 1) % edges)]);
      const double l = (b - a).norm();
      centre += 0.5 * l * (a + b);
      length += l;
    }
    if (length > 0.0) {
      centre /= length;
    } else {
      centre.setZero();
      for (int v : loop) centre += mesh.V.row(v);
      centre /= edges;
    }
    const int apex = static_cast<int>(n + static_cast<Eigen::Index>(new_vertices.size()));
    new_vertices.push_back(centre);
    for (int i = 0; i < edges; ++i)
      new_faces.push_back({loop[static_cast<std::size_t>((i + 1) % edges)], loop[static_cast<std::size_t>(i)], apex});
  }
  report.faces_added = new_faces.size();
  if (new_faces.empty()) return report;

  const Eigen::Index added_vertices = static_cast<Eigen::Index>(new_vertices.size());
  mesh.V.conservativeResize(n + added_vertices, Eigen::NoChange);
  for (Eigen::Index i = 0; i < added_vertices; ++i) mesh.V.row(n + i) = new_vertices[static_cast<std::size_t>(i)];
  const Eigen::Index faces = mesh.F.rows();
  mesh.F.conservativeResize(faces + static_cast<Eigen::Index>(new_faces.size()), Eigen::NoChange);
  for (std::size_t i = 0; i < new_faces.size(); ++i)
    for (int c = 0; c < 3; ++c) mesh.F(faces + static_cast<Eigen::Index>(i), c) = new_faces[i][static_cast<std::size_t>(c)];
  return report;
}

void taubin_smooth(TriangleSoup& mesh, int iterations, double lambda, double mu) {
  if (iterations <= 0 || mesh.F.rows() == 0) return;
  const Eigen::Index n = mesh.V.rows();
  // The edge graph in compressed rows, each neighbour once.
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(static_cast<std::size_t>(mesh.F.rows()) * 6);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = mesh.F(f, c), b = mesh.F(f, (c + 1) % 3);
      if (a == b) continue;
      pairs.emplace_back(a, b);
      pairs.emplace_back(b, a);
    }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  std::vector<std::size_t> first(static_cast<std::size_t>(n) + 1, 0);
  for (const auto& p : pairs) ++first[static_cast<std::size_t>(p.first) + 1];
  for (std::size_t v = 0; v < static_cast<std::size_t>(n); ++v) first[v + 1] += first[v];

  Vertices moved(n, 3);
  for (int step = 0; step < 2 * iterations; ++step) {
    const double factor = step % 2 == 0 ? lambda : mu;
    for (Eigen::Index v = 0; v < n; ++v) {
      const std::size_t begin = first[static_cast<std::size_t>(v)], end = first[static_cast<std::size_t>(v) + 1];
      if (begin == end) {
        moved.row(v) = mesh.V.row(v);
        continue;
      }
      Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
      for (std::size_t i = begin; i < end; ++i) sum += mesh.V.row(pairs[i].second);
      const Eigen::RowVector3d umbrella = sum / static_cast<double>(end - begin) - mesh.V.row(v);
      moved.row(v) = mesh.V.row(v) + factor * umbrella;
    }
    mesh.V.swap(moved);
  }
}

MeshRepairReport repair_mesh(TriangleSoup& mesh, const MeshRepairOptions& options) {
  MeshRepairReport report;
  if (options.max_hole_edges > 0) report = fill_holes(mesh, options.max_hole_edges);
  taubin_smooth(mesh, options.smoothing_iterations);
  return report;
}

}  // namespace seqsim
