#include "seqsim/sequences/perturbation.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <queue>
#include <utility>
#include <vector>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/geometry/decimation.hpp"
#include "seqsim/io/mesh_reader.hpp"

namespace seqsim {
namespace {

constexpr double hole_area_fraction = 0.005;  // each hole: 0.5% of the surface area

/// Random streams of one frame's seed, one per step, so a step's draws do not depend on others.
enum Stream : std::uint64_t { remesh_stream = 1, hole_stream, noise_stream, shuffle_stream };

std::size_t uniform_index(Rng& rng, std::size_t n) {
  return std::min(n - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(n)));
}

/// Only the vertices faces use, in their order (the readers' rule, so a mesh without such
/// vertices keeps its vertex correspondence).
TriangleSoup without_unreferenced_vertices(TriangleSoup mesh) {
  MeshReadStats stats;
  drop_unreferenced_vertices(mesh, stats);
  return mesh;
}

/// Each of \p splits random faces (distinct, uniform) gets a new vertex at a uniform random
/// point inside it and becomes three faces with the same orientation.
TriangleSoup split_random_faces(const TriangleSoup& mesh, std::size_t splits, Rng& rng) {
  const auto faces = static_cast<std::size_t>(mesh.F.rows());
  splits = std::min(splits, faces);
  std::vector<std::size_t> order(faces);
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (std::size_t k = 0; k < splits; ++k) std::swap(order[k], order[k + uniform_index(rng, faces - k)]);
  TriangleSoup out;
  out.V.resize(mesh.V.rows() + static_cast<Eigen::Index>(splits), 3);
  out.V.topRows(mesh.V.rows()) = mesh.V;
  out.F.resize(static_cast<Eigen::Index>(faces + 2 * splits), 3);
  out.F.topRows(mesh.F.rows()) = mesh.F;
  Eigen::Index next_face = mesh.F.rows();
  for (std::size_t k = 0; k < splits; ++k) {
    const auto f = static_cast<Eigen::Index>(order[k]);
    const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
    // A uniform point of the triangle: sqrt-warped barycentric coordinates.
    const double r1 = std::sqrt(rng.uniform()), r2 = rng.uniform();
    const auto p = mesh.V.rows() + static_cast<Eigen::Index>(k);
    out.V.row(p) = (1.0 - r1) * mesh.V.row(a) + r1 * (1.0 - r2) * mesh.V.row(b) + r1 * r2 * mesh.V.row(c);
    const int q = static_cast<int>(p);
    out.F.row(f) << a, b, q;
    out.F.row(next_face++) << b, c, q;
    out.F.row(next_face++) << c, a, q;
  }
  return out;
}

TriangleSoup remeshed(const TriangleSoup& mesh, Rng& rng) {
  const auto vertices = static_cast<double>(mesh.V.rows());
  const int kept = std::max(4, static_cast<int>(std::lround(vertices * (0.6 + 0.2 * rng.uniform()))));
  TriangleSoup coarse = decimated(mesh, kept);
  const double target = vertices * (0.95 + 0.1 * rng.uniform());
  const auto splits = static_cast<std::size_t>(std::max(0.0, target - static_cast<double>(coarse.V.rows())));
  return split_random_faces(coarse, splits, rng);
}

/// Removes about \p fraction of the area as holes of hole_area_fraction each.
TriangleSoup with_holes(const TriangleSoup& mesh, double fraction, Rng& rng) {
  const Eigen::VectorXd areas = face_areas(mesh);
  const double total = areas.sum();
  const auto faces = static_cast<std::size_t>(mesh.F.rows());
  // Faces across each undirected edge.
  std::map<std::pair<int, int>, std::vector<std::size_t>> edge_faces;
  for (std::size_t f = 0; f < faces; ++f)
    for (int k = 0; k < 3; ++k) {
      int a = mesh.F(static_cast<Eigen::Index>(f), k), b = mesh.F(static_cast<Eigen::Index>(f), (k + 1) % 3);
      if (a > b) std::swap(a, b);
      edge_faces[{a, b}].push_back(f);
    }
  std::vector<std::vector<std::size_t>> neighbours(faces);
  for (const auto& [edge, list] : edge_faces)
    for (std::size_t x : list)
      for (std::size_t y : list)
        if (x != y) neighbours[x].push_back(y);
  const int holes = std::max(1, static_cast<int>(std::lround(fraction / hole_area_fraction)));
  const double per_hole = fraction * total / holes;
  std::vector<char> removed(faces, 0);
  for (int h = 0; h < holes; ++h) {
    // The seed face by area, among faces not removed yet.
    double remaining = 0.0;
    for (std::size_t f = 0; f < faces; ++f)
      if (!removed[f]) remaining += areas(static_cast<Eigen::Index>(f));
    double pick = rng.uniform() * remaining, sum = 0.0;
    std::size_t seed = faces;
    for (std::size_t f = 0; f < faces && seed == faces; ++f)
      if (!removed[f] && (sum += areas(static_cast<Eigen::Index>(f))) >= pick) seed = f;
    if (seed == faces) break;
    // Breadth-first from the seed; a face is removed when taken, so the hole stops at its area.
    double area = 0.0;
    std::queue<std::size_t> frontier;
    std::vector<char> queued(faces, 0);
    frontier.push(seed);
    queued[seed] = 1;
    while (!frontier.empty() && area < per_hole) {
      const std::size_t f = frontier.front();
      frontier.pop();
      removed[f] = 1;
      area += areas(static_cast<Eigen::Index>(f));
      for (std::size_t g : neighbours[f])
        if (!removed[g] && !queued[g]) queued[g] = 1, frontier.push(g);
    }
  }
  TriangleSoup out;
  out.V = mesh.V;
  out.F.resize(static_cast<Eigen::Index>(std::count(removed.begin(), removed.end(), 0)), 3);
  Eigen::Index next = 0;
  for (std::size_t f = 0; f < faces; ++f)
    if (!removed[f]) out.F.row(next++) = mesh.F.row(static_cast<Eigen::Index>(f));
  return without_unreferenced_vertices(out);
}

void add_noise(TriangleSoup& mesh, double sigma, Rng& rng) {
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    for (int k = 0; k < 3; ++k) {
      // Box-Muller; 1 - u keeps the logarithm finite.
      const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();
      mesh.V(v, k) += sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
    }
}

TriangleSoup shuffled(const TriangleSoup& mesh, Rng& rng) {
  const auto n = static_cast<std::size_t>(mesh.V.rows()), m = static_cast<std::size_t>(mesh.F.rows());
  std::vector<int> position(n);  // old vertex -> new index
  std::iota(position.begin(), position.end(), 0);
  for (std::size_t k = n; k > 1; --k) std::swap(position[k - 1], position[uniform_index(rng, k)]);
  std::vector<std::size_t> face_order(m);
  std::iota(face_order.begin(), face_order.end(), std::size_t{0});
  for (std::size_t k = m; k > 1; --k) std::swap(face_order[k - 1], face_order[uniform_index(rng, k)]);
  TriangleSoup out;
  out.V.resize(mesh.V.rows(), 3);
  for (std::size_t v = 0; v < n; ++v) out.V.row(position[v]) = mesh.V.row(static_cast<Eigen::Index>(v));
  out.F.resize(mesh.F.rows(), 3);
  for (std::size_t k = 0; k < m; ++k) {
    const auto f = static_cast<Eigen::Index>(face_order[k]);
    const int start = static_cast<int>(uniform_index(rng, 3));
    for (int c = 0; c < 3; ++c)
      out.F(static_cast<Eigen::Index>(k), c) = position[static_cast<std::size_t>(mesh.F(f, (start + c) % 3))];
  }
  return out;
}

}  // namespace

TriangleSoup perturbed(const TriangleSoup& mesh, const PerturbationOptions& options, double extent, std::uint64_t seed) {
  if (!(options.holes >= 0.0 && options.holes <= 0.5)) throw OptionError("holes must be a fraction of the area in [0, 0.5]");
  if (!(std::isfinite(options.noise) && options.noise >= 0.0 && options.noise <= 0.1))
    throw OptionError("noise must be in [0, 0.1] of the extent");
  if (options.noise > 0.0 && !(std::isfinite(extent) && extent > 0.0))
    throw OptionError("noise needs a positive reference extent");
  TriangleSoup out = without_unreferenced_vertices(mesh);
  if (out.F.rows() == 0) throw NumericalError("the mesh has no faces to perturb");
  if (options.remesh) {
    Rng rng(derive_seed(seed, 0, remesh_stream));
    out = remeshed(out, rng);
  }
  if (options.holes > 0.0) {
    Rng rng(derive_seed(seed, 0, hole_stream));
    out = with_holes(out, options.holes, rng);
    if (out.F.rows() == 0) throw NumericalError("the holes left no face");
  }
  if (options.noise > 0.0) {
    Rng rng(derive_seed(seed, 0, noise_stream));
    add_noise(out, options.noise * extent, rng);
  }
  if (options.shuffle) {
    Rng rng(derive_seed(seed, 0, shuffle_stream));
    out = shuffled(out, rng);
  }
  return out;
}

}  // namespace seqsim
