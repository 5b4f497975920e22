#include "seqsim/geometry/mesh_repair.hpp"

#include "seqsim/core/error.hpp"
#include "seqsim/geometry/shape_diameter.hpp"

#include <algorithm>
#include <array>
#include <vector>

namespace seqsim {
namespace {

struct DirectedEdge {
  int from = 0;
  int to = 0;
};

/// Vertex-indexed lists in compressed rows: the entries of vertex v are items[first[v] .. first[v + 1]).
struct VertexLists {
  std::vector<std::size_t> first;
  std::vector<int> items;
  std::size_t begin(Eigen::Index v) const { return first[static_cast<std::size_t>(v)]; }
  std::size_t end(Eigen::Index v) const { return first[static_cast<std::size_t>(v) + 1]; }
};

/// Each vertex's half-edges (the next corner of each face it is a corner of), in face order.
VertexLists half_edges(const Faces& F, Eigen::Index n) {
  VertexLists lists;
  lists.first.assign(static_cast<std::size_t>(n) + 1, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = F(f, c), b = F(f, (c + 1) % 3);
      if (a == b) continue;
      ++lists.first[static_cast<std::size_t>(a) + 1];
    }
  for (std::size_t v = 0; v < static_cast<std::size_t>(n); ++v) lists.first[v + 1] += lists.first[v];
  lists.items.resize(lists.first.back());
  std::vector<std::size_t> fill(lists.first.begin(), lists.first.end() - 1);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = F(f, c), b = F(f, (c + 1) % 3);
      if (a == b) continue;
      lists.items[fill[static_cast<std::size_t>(a)]++] = b;
    }
  return lists;
}

/// The edges of exactly one face, each in the direction its face runs along it, ordered by
/// their first vertex (then by face order).
std::vector<DirectedEdge> boundary_edges(const Faces& F, Eigen::Index n) {
  const VertexLists out = half_edges(F, n);
  const auto count = [&](int from, int to) {
    int k = 0;
    for (std::size_t i = out.begin(from); i < out.end(from); ++i) k += out.items[i] == to;
    return k;
  };
  std::vector<DirectedEdge> boundary;
  for (Eigen::Index a = 0; a < n; ++a)
    for (std::size_t i = out.begin(a); i < out.end(a); ++i) {
      const int b = out.items[i];
      if (count(static_cast<int>(a), b) + count(b, static_cast<int>(a)) == 1) boundary.push_back({static_cast<int>(a), b});
    }
  return boundary;
}

}  // namespace

MeshRepairReport fill_holes(TriangleSoup& mesh, int max_hole_edges) {
  MeshRepairReport report;
  const Eigen::Index n = mesh.V.rows();
  const std::vector<DirectedEdge> boundary = boundary_edges(mesh.F, n);
  if (boundary.empty()) return report;
  // Outgoing boundary edges of each vertex: boundary is ordered by `from`, so each vertex's run
  // starts at first[v].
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
  // Closes the loop v[0] -> v[1] -> ... -> v[size - 1] -> v[0] (the direction of its faces),
  // the fill running against it.
  const auto close_loop = [&](const int* v, int edges) {
    if (edges < 3 || edges > max_hole_edges) {
      ++report.holes_left_open;
      return;
    }
    ++report.holes_filled;
    if (edges == 3) {
      new_faces.push_back({v[0], v[2], v[1]});
      return;
    }
    Eigen::RowVector3d centre = Eigen::RowVector3d::Zero();
    double length = 0.0;
    for (int i = 0; i < edges; ++i) {
      const Eigen::RowVector3d a = mesh.V.row(v[i]), b = mesh.V.row(v[(i + 1) % edges]);
      const double l = (b - a).norm();
      centre += 0.5 * l * (a + b);
      length += l;
    }
    if (length > 0.0) {
      centre /= length;
    } else {
      centre.setZero();
      for (int i = 0; i < edges; ++i) centre += mesh.V.row(v[i]);
      centre /= edges;
    }
    const int apex = static_cast<int>(n + static_cast<Eigen::Index>(new_vertices.size()));
    new_vertices.push_back(centre);
    for (int i = 0; i < edges; ++i) new_faces.push_back({v[(i + 1) % edges], v[i], apex});
  };

  // A walk along boundary edges; where it comes back to a vertex it passed (a vertex two holes
  // share, or the start), the part since then is one simple loop, closed on its own, and the
  // walk goes on from there. So two holes that touch at a vertex get a fan each.
  std::vector<int> walk;
  std::vector<long> position(static_cast<std::size_t>(n), -1);  // of each vertex in the walk
  for (std::size_t start = 0; start < boundary.size(); ++start) {
    if (used[start]) continue;
    used[start] = 1;
    walk.assign(1, boundary[start].from);
    position[static_cast<std::size_t>(boundary[start].from)] = 0;
    int current = boundary[start].to;
    while (true) {
      const long seen = position[static_cast<std::size_t>(current)];
      if (seen >= 0) {
        close_loop(walk.data() + seen, static_cast<int>(walk.size()) - static_cast<int>(seen));
        for (std::size_t i = static_cast<std::size_t>(seen) + 1; i < walk.size(); ++i)
          position[static_cast<std::size_t>(walk[i])] = -1;
        walk.resize(static_cast<std::size_t>(seen) + 1);
        if (seen == 0) break;  // back at the start: the walk is used up
      } else {
        position[static_cast<std::size_t>(current)] = static_cast<long>(walk.size());
        walk.push_back(current);
      }
      const long next = next_unused(current);
      if (next < 0) {
        ++report.holes_left_open;  // the chain ends: its faces disagree in orientation
        break;
      }
      used[static_cast<std::size_t>(next)] = 1;
      current = boundary[static_cast<std::size_t>(next)].to;
    }
    for (int v : walk) position[static_cast<std::size_t>(v)] = -1;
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
  const std::vector<std::vector<int>> graph = vertex_neighbours(mesh);  // sorted, each once
  Vertices moved(n, 3);
  for (int step = 0; step < 2 * iterations; ++step) {
    const double factor = step % 2 == 0 ? lambda : mu;
    const double* from = mesh.V.data();
    double* to = moved.data();
    for (Eigen::Index v = 0; v < n; ++v) {
      const std::vector<int>& ring = graph[static_cast<std::size_t>(v)];
      const double* p = from + 3 * v;
      double* q = to + 3 * v;
      if (ring.empty()) {
        q[0] = p[0], q[1] = p[1], q[2] = p[2];
        continue;
      }
      double sx = 0.0, sy = 0.0, sz = 0.0;
      for (int u : ring) {
        const double* r = from + 3 * static_cast<std::ptrdiff_t>(u);
        sx += r[0], sy += r[1], sz += r[2];
      }
      const double inverse = 1.0 / static_cast<double>(ring.size());
      q[0] = p[0] + factor * (sx * inverse - p[0]);
      q[1] = p[1] + factor * (sy * inverse - p[1]);
      q[2] = p[2] + factor * (sz * inverse - p[2]);
    }
    mesh.V.swap(moved);
  }
}

void validate(const MeshRepairOptions& options, const std::string& holes_name, const std::string& smoothing_name) {
  if (options.max_hole_edges < 0 || options.max_hole_edges > max_hole_edges_limit)
    throw OptionError(holes_name + " must be in [0, " + std::to_string(max_hole_edges_limit) + "], not " +
                      std::to_string(options.max_hole_edges));
  if (options.smoothing_iterations < 0 || options.smoothing_iterations > max_smoothing_iterations)
    throw OptionError(smoothing_name + " must be in [0, " + std::to_string(max_smoothing_iterations) + "], not " +
                      std::to_string(options.smoothing_iterations));
}

MeshRepairReport repair_mesh(TriangleSoup& mesh, const MeshRepairOptions& options) {
  MeshRepairReport report;
  if (options.max_hole_edges > 0) report = fill_holes(mesh, options.max_hole_edges);
  taubin_smooth(mesh, options.smoothing_iterations);
  return report;
}

}  // namespace seqsim
