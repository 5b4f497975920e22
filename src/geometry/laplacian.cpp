#include "seqsim/geometry/laplacian.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "seqsim/core/error.hpp"

namespace seqsim {
namespace {

/// Union-find with path halving, for the connected components of the used faces.
class DisjointSets {
 public:
  explicit DisjointSets(Eigen::Index n) : parent_(static_cast<std::size_t>(n)) {
    std::iota(parent_.begin(), parent_.end(), Eigen::Index{0});
  }
  Eigen::Index find(Eigen::Index x) {
    while (parent_[static_cast<std::size_t>(x)] != x) {
      auto& p = parent_[static_cast<std::size_t>(x)];
      p = parent_[static_cast<std::size_t>(p)];
      x = p;
    }
    return x;
  }
  void unite(Eigen::Index a, Eigen::Index b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }

 private:
  std::vector<Eigen::Index> parent_;
};

/// Below this share of a face's largest |e_i . e_j| a weight does not join two corners into one
/// piece: near the rounding of the elimination, where a piece held on by such weights alone
/// makes W - sigma B numerically singular (its constant mode has no stiffness to the rest).
constexpr double detached_coupling = 1e-8;
/// A piece of the weight graph with less than this share of the mass is no surface: a sliver
/// folded onto its own corner (smoothing can make one), dangling from the mesh by one corner.
constexpr double detached_mass_share = 1e-10;

/// Removes from the operator the pieces of the weight graph (\p coupled) with almost no mass:
/// their faces are dropped (from \p used_faces and their \p half_cots and \p edges), their
/// vertices become inactive (counted as detached_vertices), and \p sets is rebuilt from the faces
/// left. Meshes without such pieces are not touched.
void drop_detached_pieces(const Faces& F, CotanLaplacian& op, DisjointSets& coupled, DisjointSets& sets,
                          std::vector<int>& used_faces, std::vector<double>& half_cots,
                          std::vector<std::pair<int, int>>& edges) {
  const Eigen::Index n = op.mass.size();
  std::vector<double> piece_mass(static_cast<std::size_t>(n), 0.0);
  double total = 0.0;
  for (Eigen::Index v = 0; v < n; ++v)
    if (op.active[v]) {
      piece_mass[static_cast<std::size_t>(coupled.find(v))] += op.mass[v];
      total += op.mass[v];
    }
  std::vector<char> detached(static_cast<std::size_t>(n), 0);
  bool any = false;
  for (Eigen::Index v = 0; v < n; ++v)
    if (op.active[v] && piece_mass[static_cast<std::size_t>(coupled.find(v))] < detached_mass_share * total) {
      detached[static_cast<std::size_t>(v)] = 1;
      any = true;
    }
  if (!any) return;
  // The faces left, in order; their corners are what stays active.
  std::size_t kept = 0;
  sets = DisjointSets(n);
  const Eigen::VectorXi was_active = op.active;
  op.active.setZero();
  for (std::size_t u = 0; u < used_faces.size(); ++u) {
    const int f = used_faces[u];
    const int c[3] = {F(f, 0), F(f, 1), F(f, 2)};
    if (detached[static_cast<std::size_t>(c[0])] || detached[static_cast<std::size_t>(c[1])] ||
        detached[static_cast<std::size_t>(c[2])])
      continue;
    used_faces[kept] = f;
    for (int k = 0; k < 3; ++k) {
      half_cots[3 * kept + static_cast<std::size_t>(k)] = half_cots[3 * u + static_cast<std::size_t>(k)];
      edges[3 * kept + static_cast<std::size_t>(k)] = edges[3 * u + static_cast<std::size_t>(k)];
      op.active[c[k]] = 1;
    }
    sets.unite(c[0], c[1]);
    sets.unite(c[1], c[2]);
    ++kept;
  }
  used_faces.resize(kept);
  half_cots.resize(3 * kept);
  edges.resize(3 * kept);
  // The detached vertices, and any whose every face touched them.
  for (Eigen::Index v = 0; v < n; ++v)
    if (was_active[v] && !op.active[v]) {
      op.mass[v] = 0.0;
      ++op.report.detached_vertices;
    }
}

}  // namespace

CotanLaplacian cotan_laplacian(const TriangleSoup& mesh, const LaplacianOptions& options) {
  if (!(options.max_cotangent > 0.0)) throw NumericalError("laplacian: max_cotangent must be positive");
  const Eigen::Index n = mesh.V.rows(), m = mesh.F.rows();
  CotanLaplacian op;
  op.report.vertices = n;
  op.report.faces = m;
  op.mass = Eigen::VectorXd::Zero(n);
  op.active = Eigen::VectorXi::Zero(n);
  op.component = Eigen::VectorXi::Constant(n, -1);

  // Each used face's three half cotangents (the edge opposite corner k joins corners k + 1 and
  // k + 2), summed into W after its pattern is known.
  std::vector<int> used_faces;
  used_faces.reserve(static_cast<std::size_t>(m));
  std::vector<double> half_cots;
  half_cots.reserve(static_cast<std::size_t>(3 * m));
  std::vector<std::pair<int, int>> edges;
  edges.reserve(static_cast<std::size_t>(3 * m));
  DisjointSets sets(n);
  // Corners joined by a non-negligible weight: a needle glued to the surface at one corner only
  // (two corners nearly coincident) couples to it by about (short edge / long edge) of its own
  // weight, and a piece held on by such faces alone is detached below.
  DisjointSets coupled(n);
  double used_area = 0.0;

  for (Eigen::Index f = 0; f < m; ++f) {
    const int c[3] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    for (int k = 0; k < 3; ++k)
      if (c[k] < 0 || c[k] >= n)
        throw NumericalError("laplacian: face " + std::to_string(f) + " refers to vertex " + std::to_string(c[k]) +
                             " of " + std::to_string(n));
    if (c[0] == c[1] || c[1] == c[2] || c[2] == c[0]) {
      ++op.report.collapsed_faces;
      continue;
    }
    const Eigen::Vector3d p[3] = {mesh.V.row(c[0]).transpose(), mesh.V.row(c[1]).transpose(),
                                  mesh.V.row(c[2]).transpose()};
    for (int k = 0; k < 3; ++k)
      if (!p[k].allFinite())
        throw NumericalError("laplacian: vertex " + std::to_string(c[k]) + " has a non-finite coordinate");
    // e[k] is the edge opposite corner k; e[0] + e[1] + e[2] = 0.
    const Eigen::Vector3d e[3] = {p[2] - p[1], p[0] - p[2], p[1] - p[0]};
    const double longest2 = std::max({e[0].squaredNorm(), e[1].squaredNorm(), e[2].squaredNorm()});
    if (longest2 == 0.0) {
      ++op.report.collapsed_faces;
      continue;
    }
    const double area = 0.5 * e[1].cross(e[2]).norm();
    const double area_floor = longest2 / (2.0 * options.max_cotangent);
    const double weight_area = std::max(area, area_floor);
    if (area < area_floor) ++op.report.regularized_faces;
    // dot[k] = (edge vectors leaving corner k) dotted; cot of the angle at k = dot[k] / (2 area).
    const double dot[3] = {-e[1].dot(e[2]), -e[2].dot(e[0]), -e[0].dot(e[1])};
    used_faces.push_back(static_cast<int>(f));
    const double largest_dot = std::max({std::abs(dot[0]), std::abs(dot[1]), std::abs(dot[2])});
    for (int k = 0; k < 3; ++k) {
      // Edge opposite k joins corners i and j: the element matrix entry is e_i . e_j / (4 area).
      const int i = c[(k + 1) % 3], j = c[(k + 2) % 3];
      half_cots.push_back(dot[k] / (4.0 * weight_area));
      edges.emplace_back(std::min(i, j), std::max(i, j));
      if (std::abs(dot[k]) > detached_coupling * largest_dot) coupled.unite(i, j);
    }
    // Mixed Voronoi area (Meyer et al. 2002, figure 4), with the true area.
    if (area > 0.0) {
      const int obtuse = dot[0] < 0.0 ? 0 : dot[1] < 0.0 ? 1 : dot[2] < 0.0 ? 2 : -1;
      if (obtuse >= 0) {
        ++op.report.obtuse_faces;
        for (int k = 0; k < 3; ++k) op.mass[c[k]] += (k == obtuse ? 0.5 : 0.25) * area;
      } else {
        const double cot[3] = {dot[0] / (2.0 * area), dot[1] / (2.0 * area), dot[2] / (2.0 * area)};
        for (int k = 0; k < 3; ++k) {
          const int a = (k + 1) % 3, b = (k + 2) % 3;
          // Corner k touches the edges opposite a and b; each contributes |edge|^2 cot(opposite angle) / 8.
          op.mass[c[k]] += (e[a].squaredNorm() * cot[a] + e[b].squaredNorm() * cot[b]) / 8.0;
        }
      }
      used_area += area;
    }
    for (int k = 0; k < 3; ++k) op.active[c[k]] = 1;
    sets.unite(c[0], c[1]);
    sets.unite(c[1], c[2]);
  }
  if (!(used_area > 0.0))
    throw NumericalError("laplacian: no face has positive area (" + std::to_string(m) + " faces, " +
                         std::to_string(op.report.collapsed_faces) + " collapsed)");

  drop_detached_pieces(mesh.F, op, coupled, sets, used_faces, half_cots, edges);

  std::sort(edges.begin(), edges.end());
  for (std::size_t a = 0; a < edges.size();) {
    std::size_t b = a;
    while (b < edges.size() && edges[b] == edges[a]) ++b;
    if (b - a == 1) ++op.report.boundary_edges;
    if (b - a >= 3) ++op.report.nonmanifold_edges;
    a = b;
  }
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());  // W's off-diagonal pattern

  double positive_mass = 0.0;
  Eigen::Index positive_count = 0;
  for (Eigen::Index v = 0; v < n; ++v)
    if (op.active[v] && op.mass[v] > 0.0) {
      positive_mass += op.mass[v];
      ++positive_count;
    }
  const double mass_floor = 1e-8 * positive_mass / static_cast<double>(positive_count);
  std::vector<Eigen::Index> label(static_cast<std::size_t>(n), -1);
  for (Eigen::Index v = 0; v < n; ++v) {
    if (!op.active[v]) {
      ++op.report.unreferenced_vertices;
      continue;
    }
    if (!(op.mass[v] > 0.0)) {
      op.mass[v] = mass_floor;
      ++op.report.zero_mass_vertices;
    }
    auto& root_label = label[static_cast<std::size_t>(sets.find(v))];
    if (root_label < 0) root_label = op.report.components++;
    op.component[v] = static_cast<int>(root_label);
  }
  op.report.unreferenced_vertices -= op.report.detached_vertices;  // counted apart

  // W in compressed columns, assembled directly: the pattern is the used edges both ways and the
  // diagonal of the used vertices, rows ascending in each column. Each entry sums its
  // contributions in face order, corner by corner, (i, j), (j, i), (i, i), (j, j): the order
  // setFromTriplets would sum the same triplets in, so the same bits (a sum starts from -0, which
  // adds exactly). Without the 12 triplets per face and their sort this is several times faster.
  std::vector<int> outer(static_cast<std::size_t>(n) + 1, 0);
  for (const auto& [low, high] : edges) {
    ++outer[static_cast<std::size_t>(low) + 1];
    ++outer[static_cast<std::size_t>(high) + 1];
  }
  for (Eigen::Index v = 0; v < n; ++v)
    if (op.active[v]) ++outer[static_cast<std::size_t>(v) + 1];
  std::partial_sum(outer.begin(), outer.end(), outer.begin());
  std::vector<int> rows(static_cast<std::size_t>(outer.back()));
  {
    std::vector<int> fill(outer.begin(), outer.end() - 1);
    for (Eigen::Index v = 0; v < n; ++v)
      if (op.active[v]) rows[static_cast<std::size_t>(fill[static_cast<std::size_t>(v)]++)] = static_cast<int>(v);
    for (const auto& [low, high] : edges) {
      rows[static_cast<std::size_t>(fill[static_cast<std::size_t>(low)]++)] = high;
      rows[static_cast<std::size_t>(fill[static_cast<std::size_t>(high)]++)] = low;
    }
    for (Eigen::Index v = 0; v < n; ++v)
      std::sort(rows.begin() + outer[static_cast<std::size_t>(v)], rows.begin() + outer[static_cast<std::size_t>(v) + 1]);
  }
  std::vector<double> values(rows.size(), -0.0);
  const auto add = [&](int row, int column, double value) {  // (row, column) is in the pattern
    const auto first = rows.begin() + outer[static_cast<std::size_t>(column)];
    const auto last = rows.begin() + outer[static_cast<std::size_t>(column) + 1];
    values[static_cast<std::size_t>(std::lower_bound(first, last, row) - rows.begin())] += value;
  };
  for (std::size_t u = 0; u < used_faces.size(); ++u) {
    const Eigen::Index f = used_faces[u];
    for (int k = 0; k < 3; ++k) {
      const int i = mesh.F(f, (k + 1) % 3), j = mesh.F(f, (k + 2) % 3);
      const double half_cot = half_cots[3 * u + static_cast<std::size_t>(k)];
      add(i, j, -half_cot);
      add(j, i, -half_cot);
      add(i, i, half_cot);
      add(j, j, half_cot);
    }
  }
  op.W = Eigen::Map<const Eigen::SparseMatrix<double>>(n, n, static_cast<Eigen::Index>(rows.size()), outer.data(),
                                                       rows.data(), values.data());
  return op;
}

Eigen::VectorXd kinetic_density(const Eigen::VectorXd& mean_curvature, double area, double epsilon) {
  if (!(area > 0.0)) throw NumericalError("kinetic density: the surface has zero area");
  const double scale = std::sqrt(area / (4.0 * M_PI));
  Eigen::VectorXd density(mean_curvature.size());
  for (Eigen::Index v = 0; v < density.size(); ++v) {
    const double h = scale * mean_curvature[v];
    density[v] = std::isfinite(h) ? std::max(epsilon, h) : epsilon;
  }
  return density;
}

}  // namespace seqsim
