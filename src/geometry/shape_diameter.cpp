#include "seqsim/geometry/shape_diameter.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"

namespace seqsim {
namespace {

constexpr double pi = 3.14159265358979323846;

/// +1 for outward-facing triangles (positive signed volume), -1 for inward-facing ones.
double orientation_sign(const TriangleSoup& mesh) {
  double volume = 0.0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    volume += a.dot(b.cross(c));
  }
  return volume < 0.0 ? -1.0 : 1.0;
}

/// Orthonormal tangents of a unit vector (Duff et al., "Building an orthonormal basis, revisited",
/// JCGT 2017): continuous except across n.z = 0, where any basis is as good.
void tangent_frame(const Eigen::Vector3d& n, Eigen::Vector3d& t1, Eigen::Vector3d& t2) {
  const double sign = std::copysign(1.0, n.z());
  const double a = -1.0 / (sign + n.z());
  const double b = n.x() * n.y() * a;
  t1 = Eigen::Vector3d(1.0 + sign * n.x() * n.x() * a, sign * b, -sign * n.x());
  t2 = Eigen::Vector3d(b, sign + n.y() * n.y() * a, -n.y());
}

/// #V flags: 1 for a vertex of some face.
std::vector<char> referenced_vertices(const TriangleSoup& mesh) {
  std::vector<char> referenced(static_cast<std::size_t>(mesh.V.rows()), 0);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) referenced[static_cast<std::size_t>(mesh.F(f, k))] = 1;
  return referenced;
}

}  // namespace

void validate(const ShapeDiameterOptions& o, const char* prefix) {
  const std::string p = prefix;
  if (!(o.cone_angle > 0.0 && o.cone_angle < 180.0))
    throw OptionError(p + "cone_angle must be in (0, 180) degrees");
  if (o.rays < 1 || o.rays > 4096) throw OptionError(p + "rays must be in [1, 4096]");
  if (!(o.trim_low >= 0.0 && o.trim_high >= 0.0 && o.trim_low + o.trim_high < 1.0))
    throw OptionError(p + "trim_low and trim_high must be non-negative with a sum below 1");
  if (o.smoothing_passes < 0 || o.smoothing_passes > 1000) throw OptionError(p + "smoothing_passes must be in [0, 1000]");
  if (!(o.normalization_quantile > 0.0 && o.normalization_quantile <= 1.0))
    throw OptionError(p + "normalization_quantile must be in (0, 1]");
}

std::vector<Eigen::Vector3d> cone_directions(const ShapeDiameterOptions& options, double azimuth) {
  const int n = options.rays;
  const double cos_half = std::cos(0.5 * options.cone_angle * pi / 180.0);
  const double golden_angle = pi * (3.0 - std::sqrt(5.0));
  std::vector<Eigen::Vector3d> directions;
  directions.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double z = 1.0 - (1.0 - cos_half) * (k + 0.5) / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = k * golden_angle + azimuth;
    directions.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  return directions;
}

double trimmed_mean(std::vector<double>& lengths, double trim_low, double trim_high) {
  std::sort(lengths.begin(), lengths.end());
  const auto m = static_cast<std::ptrdiff_t>(lengths.size());
  // The small epsilon keeps 0.3 x 50 = 15 from flooring to 14 through rounding.
  std::ptrdiff_t low = static_cast<std::ptrdiff_t>(std::floor(trim_low * static_cast<double>(m) + 1e-9));
  std::ptrdiff_t high = static_cast<std::ptrdiff_t>(std::floor(trim_high * static_cast<double>(m) + 1e-9));
  if (low + high >= m) {  // cannot happen for trim_low + trim_high < 1; keep one value anyway
    low = std::min(low, m - 1);
    high = m - 1 - low;
  }
  double sum = 0.0;
  for (std::ptrdiff_t k = low; k < m - high; ++k) sum += lengths[static_cast<std::size_t>(k)];
  return sum / static_cast<double>(m - high - low);
}

Vertices vertex_normals(const TriangleSoup& mesh) {
  Vertices N = Vertices::Zero(mesh.V.rows(), 3);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    const Eigen::RowVector3d area_normal = (b - a).cross(c - a).transpose();  // twice the area, outward
    for (int k = 0; k < 3; ++k) N.row(mesh.F(f, k)) += area_normal;
  }
  for (Eigen::Index i = 0; i < N.rows(); ++i) {
    const double length = N.row(i).norm();
    if (length > 0.0) N.row(i) /= length;
  }
  return N;
}

std::vector<std::vector<int>> vertex_neighbours(const TriangleSoup& mesh) {
  std::vector<std::vector<int>> neighbours(static_cast<std::size_t>(mesh.V.rows()));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
      neighbours[static_cast<std::size_t>(a)].push_back(b);
      neighbours[static_cast<std::size_t>(b)].push_back(a);
    }
  for (auto& list : neighbours) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  return neighbours;
}

Eigen::VectorXd shape_diameter_at_points(const RayScene& scene, const TriangleSoup& mesh, const Vertices& points,
                                         const Vertices& normals, const ShapeDiameterOptions& options,
                                         std::uint64_t seed, RayCounts* counts) {
  const Eigen::Index count = points.rows();
  Eigen::VectorXd values = Eigen::VectorXd::Constant(count, std::numeric_limits<double>::quiet_NaN());
  const std::vector<Eigen::Vector3d> pattern = cone_directions(options, 0.0);
  const double sign = orientation_sign(mesh);
  // Hits closer than this are the ray's own vertex or face (t = 0 up to float rounding).
  const Eigen::Vector3d extent = bounding_box_extent(mesh);
  const auto t_near = static_cast<float>(1e-5 * extent.norm());
  std::atomic<std::int64_t> cast{0}, missed{0}, rejected{0}, without{0};
  // (b - a) x (c - a) of every face, once: hits test it against their ray.
  std::vector<Eigen::Vector3d> face_normals(static_cast<std::size_t>(mesh.F.rows()));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    face_normals[static_cast<std::size_t>(f)] = (b - a).cross(c - a);
  }

  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, count, 32), [&](const tbb::blocked_range<Eigen::Index>& range) {
    std::vector<Ray> rays(pattern.size());
    std::vector<RayHit> hits(pattern.size());
    std::vector<Eigen::Vector3d> directions(pattern.size());
    std::vector<double> lengths;
    lengths.reserve(pattern.size());
    std::int64_t local_cast = 0, local_missed = 0, local_rejected = 0, local_without = 0;
    for (Eigen::Index i = range.begin(); i != range.end(); ++i) {
      const Eigen::Vector3d normal = normals.row(i).transpose();
      if (!(normal.squaredNorm() > 0.5)) {  // no normal: no cone
        ++local_without;
        continue;
      }
      const Eigen::Vector3d axis = -normal;  // into the volume
      Eigen::Vector3d t1, t2;
      tangent_frame(axis, t1, t2);
      Rng rng(derive_seed(seed, 0, 0, static_cast<std::uint64_t>(i)));
      const double azimuth = 2.0 * pi * rng.uniform();
      const double ca = std::cos(azimuth), sa = std::sin(azimuth);
      const Eigen::Vector3d origin = points.row(i).transpose();
      for (std::size_t k = 0; k < pattern.size(); ++k) {
        const Eigen::Vector3d& p = pattern[k];
        const double x = ca * p.x() - sa * p.y(), y = sa * p.x() + ca * p.y();
        const Eigen::Vector3d d = (x * t1 + y * t2 + p.z() * axis).normalized();
        directions[k] = d;
        Ray& ray = rays[k];
        for (int c = 0; c < 3; ++c) {
          ray.origin[c] = static_cast<float>(origin[c]);
          ray.direction[c] = static_cast<float>(d[c]);
        }
        ray.t_near = t_near;
        ray.t_far = std::numeric_limits<float>::infinity();
      }
      scene.intersect(rays.data(), hits.data(), rays.size());
      local_cast += static_cast<std::int64_t>(rays.size());
      lengths.clear();
      for (std::size_t k = 0; k < hits.size(); ++k) {
        if (hits[k].face < 0) {
          ++local_missed;
          continue;
        }
        // Accept only exits: the hit triangle's outward normal along the ray (section IV: ignore
        // intersections whose normal points like the origin's).
        if (!(sign * face_normals[static_cast<std::size_t>(hits[k].face)].dot(directions[k]) > 0.0)) {
          ++local_rejected;
          continue;
        }
        lengths.push_back(static_cast<double>(hits[k].distance));
      }
      if (lengths.empty()) {
        ++local_without;
        continue;
      }
      values[i] = trimmed_mean(lengths, options.trim_low, options.trim_high);
    }
    cast += local_cast;
    missed += local_missed;
    rejected += local_rejected;
    without += local_without;
  });
  if (counts) {
    counts->cast = cast.load();
    counts->missed = missed.load();
    counts->rejected = rejected.load();
    counts->points_without_value = without.load();
  }
  return values;
}

double area_weighted_quantile(const TriangleSoup& mesh, const Eigen::VectorXd& values, double q) {
  const Eigen::Index n = mesh.V.rows();
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(n);
  const Eigen::VectorXd areas = face_areas(mesh);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) weight[mesh.F(f, k)] += areas[f];
  std::vector<int> order;
  order.reserve(static_cast<std::size_t>(n));
  double total = 0.0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (weight[i] > 0.0) {
      order.push_back(static_cast<int>(i));
      total += weight[i];
    }
  if (order.empty()) return 0.0;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return values[a] != values[b] ? values[a] < values[b] : a < b; });
  double below = 0.0;
  for (int i : order) {
    below += weight[i];
    if (below >= q * total) return values[i];
  }
  return values[order.back()];
}

ShapeDiameterValues shape_diameter(const TriangleSoup& mesh, const RayScene& scene,
                                   const ShapeDiameterOptions& options, std::uint64_t seed) {
  validate(options, "");
  if (scene.vertex_count() != mesh.V.rows()) throw NumericalError("shape diameter: the ray scene holds another mesh");
  const Eigen::Index n = mesh.V.rows();
  const std::vector<char> referenced = referenced_vertices(mesh);
  Vertices normals = vertex_normals(mesh);
  if (orientation_sign(mesh) < 0.0) normals = -normals;

  ShapeDiameterValues result;
  Eigen::VectorXd raw = shape_diameter_at_points(scene, mesh, mesh.V, normals, options, seed, &result.counts);
  // Vertices in no face have no normal and are not part of the surface: not counted as gaps.
  std::int64_t unreferenced = 0;
  for (Eigen::Index i = 0; i < n; ++i) unreferenced += !referenced[static_cast<std::size_t>(i)];
  result.counts.points_without_value -= unreferenced;

  double sum = 0.0;
  std::int64_t valid = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (std::isfinite(raw[i])) {
      sum += raw[i];
      ++valid;
    }
  if (valid == 0)
    throw NumericalError("shape diameter: no ray cast from the surface hit its inside (" +
                         std::to_string(result.counts.cast) + " rays, " + std::to_string(result.counts.missed) +
                         " missed, " + std::to_string(result.counts.rejected) +
                         " hit a front face): the mesh encloses no volume");

  // Fill gaps from their border inward: each pass gives an unvalued vertex the mean of its valued
  // neighbours (values of this pass only become visible to the next, so the order does not matter).
  const auto neighbours = vertex_neighbours(mesh);
  std::vector<int> gaps;
  for (Eigen::Index i = 0; i < n; ++i)
    if (referenced[static_cast<std::size_t>(i)] && !std::isfinite(raw[i])) gaps.push_back(static_cast<int>(i));
  while (!gaps.empty()) {
    std::vector<std::pair<int, double>> filled;
    std::vector<int> remaining;
    for (int v : gaps) {
      double s = 0.0;
      int c = 0;
      for (int u : neighbours[static_cast<std::size_t>(v)])
        if (std::isfinite(raw[u])) {
          s += raw[u];
          ++c;
        }
      if (c > 0) filled.emplace_back(v, s / c);
      else remaining.push_back(v);
    }
    if (filled.empty()) {  // components where no ray was accepted: the mean of all values
      for (int v : remaining) raw[v] = sum / static_cast<double>(valid);
      break;
    }
    for (const auto& [v, value] : filled) raw[v] = value;
    gaps = std::move(remaining);
  }
  for (Eigen::Index i = 0; i < n; ++i)
    if (!referenced[static_cast<std::size_t>(i)]) raw[i] = 0.0;

  Eigen::VectorXd smoothed = raw;
  for (int pass = 0; pass < options.smoothing_passes; ++pass) {
    Eigen::VectorXd next = smoothed;
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto& ring = neighbours[static_cast<std::size_t>(i)];
      if (ring.empty()) continue;
      double s = smoothed[i];
      for (int u : ring) s += smoothed[u];
      next[i] = s / static_cast<double>(ring.size() + 1);
    }
    smoothed = std::move(next);
  }
  const double maximum = smoothed.maxCoeff();
  if (!(maximum > 0.0) || !std::isfinite(maximum))
    throw NumericalError("shape diameter: the largest diameter is not positive");
  const double scale = options.normalization_quantile >= 1.0
                           ? maximum
                           : area_weighted_quantile(mesh, smoothed, options.normalization_quantile);
  if (!(scale > 0.0)) throw NumericalError("shape diameter: the normalising quantile of the diameters is not positive");
  result.raw = std::move(raw);
  result.normalized = (smoothed / scale).cwiseMin(1.0);
  result.smoothed = std::move(smoothed);
  return result;
}

}  // namespace seqsim
