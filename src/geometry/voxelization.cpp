#include "seqsim/geometry/voxelization.hpp"

#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <sstream>
#include <vector>

#include "seqsim/core/error.hpp"

namespace seqsim {

double VolumeSamples::volume() const {
  const double side = voxel_size / subsamples;
  return weights.sum() * side * side * side;
}

Eigen::Vector3d VolumeSamples::centroid() const { return (points.transpose() * weights) / weights.sum(); }

namespace {

void initialize_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

/// Unsigned distance (world units) to the mesh within \p band voxels, background band x voxel.
openvdb::FloatGrid::Ptr unsigned_distance(const TriangleSoup& mesh, double voxel_size, float band) {
  initialize_openvdb();
  // meshToVolume's adapter reads index-space points: world / voxel_size (world points would give
  // a nearly empty grid without any error).
  std::vector<openvdb::Vec3s> points(static_cast<std::size_t>(mesh.V.rows()));
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i)
    points[static_cast<std::size_t>(i)] =
        openvdb::Vec3s(static_cast<float>(mesh.V(i, 0) / voxel_size), static_cast<float>(mesh.V(i, 1) / voxel_size),
                       static_cast<float>(mesh.V(i, 2) / voxel_size));
  std::vector<openvdb::Vec3I> triangles(static_cast<std::size_t>(mesh.F.rows()));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    triangles[static_cast<std::size_t>(f)] =
        openvdb::Vec3I(static_cast<openvdb::Index32>(mesh.F(f, 0)), static_cast<openvdb::Index32>(mesh.F(f, 1)),
                       static_cast<openvdb::Index32>(mesh.F(f, 2)));
  const openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3s, openvdb::Vec3I> adapter(points, triangles);
  const openvdb::math::Transform::Ptr transform = openvdb::math::Transform::createLinearTransform(voxel_size);
  return openvdb::tools::meshToVolume<openvdb::FloatGrid>(adapter, *transform, band, band,
                                                          openvdb::tools::UNSIGNED_DISTANCE_FIELD);
}

enum Label : std::uint8_t { Unknown = 0, Wall = 1, Exterior = 2 };

}  // namespace

VolumeSamples voxelize_interior(const TriangleSoup& mesh, const VoxelizationOptions& options) {
  const double dx = options.voxel_size;
  if (!(dx > 0.0) || !std::isfinite(dx))
    throw NumericalError("voxelization: the voxel size must be positive (got " + std::to_string(dx) + ")");
  if (!(options.hole_closing >= 0.0)) throw NumericalError("voxelization: the hole-closing radius must be >= 0");
  if (options.subsamples < 1 || options.subsamples > 8)
    throw NumericalError("voxelization: subsamples must be in [1, 8]");
  if (mesh.F.rows() == 0 || mesh.V.rows() == 0) throw NumericalError("voxelization: the mesh has no faces");
  const Eigen::Vector3d lo = mesh.V.colwise().minCoeff().transpose(), hi = mesh.V.colwise().maxCoeff().transpose();
  const double across = (hi - lo).maxCoeff() / dx;
  if (!(across <= options.max_voxels_across)) {
    std::ostringstream message;
    message << "voxelization: the frame is " << across << " voxels across (more than " << options.max_voxels_across
            << "); it is much larger than the run's first frame, which fixed the voxel size";
    throw NumericalError(message.str());
  }

  // OpenVDB addresses voxels with 32-bit coordinates: a frame far from the origin in voxel units
  // (a stray coordinate of 1e9 against a voxel of a few centimetres) has no valid index.
  constexpr double max_index = 1 << 28;
  if (!((lo / dx).cwiseAbs().maxCoeff() < max_index && (hi / dx).cwiseAbs().maxCoeff() < max_index))
    throw NumericalError("voxelization: the frame lies more than 2^28 voxels from the origin; it is far from the "
                         "run's first frame, which fixed the voxel size");

  // Wall half-thickness r (voxels) and the reach of the signed-distance search.
  const double r = std::sqrt(3.0) / 2.0 + options.hole_closing;
  const int reach = static_cast<int>(std::ceil(2.0 * r + 1.5));
  const int margin = reach + 2;
  // Distances are needed up to just beyond the wall: S only needs exterior voxels next to it (a
  // farther e, whose distance is clamped at the band, can only make its term larger).
  const float band = static_cast<float>(std::ceil(r) + 2.0);
  const Eigen::Vector3i first = (lo / dx).array().floor().cast<int>() - margin;
  const Eigen::Vector3i last = (hi / dx).array().ceil().cast<int>() + margin;
  const Eigen::Vector3i n = last - first + Eigen::Vector3i::Ones();
  const long total = static_cast<long>(n.x()) * n.y() * n.z();
  if (total > options.max_grid_voxels)
    throw NumericalError("voxelization: a grid of " + std::to_string(total) + " voxels is too large (limit " +
                         std::to_string(options.max_grid_voxels) + "); use fewer voxels across");

  // Dense copy of the unsigned distances, in voxel units; x fastest.
  const openvdb::FloatGrid::Ptr grid = unsigned_distance(mesh, dx, band);
  const auto at = [&](int i, int j, int k) {
    return static_cast<std::size_t>((static_cast<long>(k) * n.y() + j) * n.x() + i);
  };
  std::vector<float> distance(static_cast<std::size_t>(total));
  std::vector<std::uint8_t> label(static_cast<std::size_t>(total), Unknown);
  tbb::parallel_for(0, n.z(), [&](int k) {
    openvdb::FloatGrid::ConstAccessor accessor = grid->getConstAccessor();
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i) {
        const float d =
            accessor.getValue(openvdb::Coord(first.x() + i, first.y() + j, first.z() + k)) / static_cast<float>(dx);
        distance[at(i, j, k)] = d;
        if (d <= r) label[at(i, j, k)] = Wall;
      }
  });

  // Exterior: 6-connected flood fill from the border (which the margin keeps clear of the wall).
  std::vector<std::size_t> queue;
  const auto seed = [&](int i, int j, int k) {
    const std::size_t v = at(i, j, k);
    if (label[v] == Unknown) label[v] = Exterior, queue.push_back(v);
  };
  for (int k = 0; k < n.z(); ++k)
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i)
        if (i == 0 || j == 0 || k == 0 || i == n.x() - 1 || j == n.y() - 1 || k == n.z() - 1) seed(i, j, k);
  const long stride_y = n.x(), stride_z = static_cast<long>(n.x()) * n.y();
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::size_t v = queue[head];
    const long i = static_cast<long>(v % static_cast<std::size_t>(n.x()));
    const long j = static_cast<long>((v / static_cast<std::size_t>(n.x())) % static_cast<std::size_t>(n.y()));
    const long k = static_cast<long>(v / static_cast<std::size_t>(stride_z));
    const auto visit = [&](long w) {
      if (label[static_cast<std::size_t>(w)] == Unknown)
        label[static_cast<std::size_t>(w)] = Exterior, queue.push_back(static_cast<std::size_t>(w));
    };
    const long s = static_cast<long>(v);
    if (i > 0) visit(s - 1);
    if (i < n.x() - 1) visit(s + 1);
    if (j > 0) visit(s - stride_y);
    if (j < n.y() - 1) visit(s + stride_y);
    if (k > 0) visit(s - stride_z);
    if (k < n.z() - 1) visit(s + stride_z);
  }

  // Signed distance of wall voxels, S(x) = min over exterior e within reach of |x - e| - d(e)
  // (positive inside); no exterior voxel within reach means deep inside. Only exterior voxels in
  // the band (d < band) are candidates: farther ones have d clamped at the band, so their terms
  // are never below the -d(x) that the candidates along the normal reach. Computed by splatting
  // each candidate over the wall voxels within reach (the candidates are a thin layer, the wall is
  // 2 r thick) with an atomic minimum, which does not depend on the order.
  std::vector<std::size_t> wall;
  std::vector<std::int32_t> wall_index(static_cast<std::size_t>(total), -1);
  std::vector<std::size_t> candidates;
  for (std::size_t v = 0; v < label.size(); ++v) {
    if (label[v] == Wall) wall_index[v] = static_cast<std::int32_t>(wall.size()), wall.push_back(v);
    if (label[v] == Exterior && distance[v] < band) candidates.push_back(v);
  }
  struct Offset {
    int a, b, c;
    float length;
  };
  std::vector<Offset> ball;
  for (int c = -reach; c <= reach; ++c)
    for (int b = -reach; b <= reach; ++b)
      for (int a = -reach; a <= reach; ++a)
        if (a * a + b * b + c * c <= reach * reach)
          ball.push_back({a, b, c, static_cast<float>(std::sqrt(static_cast<double>(a * a + b * b + c * c)))});
  std::vector<std::atomic<float>> nearest(wall.size());
  for (auto& value : nearest) value.store(std::numeric_limits<float>::infinity(), std::memory_order_relaxed);
  tbb::parallel_for(std::size_t{0}, candidates.size(), [&](std::size_t q) {
    const std::size_t e = candidates[q];
    const int i = static_cast<int>(e % static_cast<std::size_t>(n.x()));
    const int j = static_cast<int>((e / static_cast<std::size_t>(n.x())) % static_cast<std::size_t>(n.y()));
    const int k = static_cast<int>(e / static_cast<std::size_t>(stride_z));
    const float de = distance[e];
    for (const Offset& o : ball) {
      const int a = i + o.a, b = j + o.b, c = k + o.c;
      if (a < 0 || b < 0 || c < 0 || a >= n.x() || b >= n.y() || c >= n.z()) continue;
      const std::int32_t w = wall_index[at(a, b, c)];
      if (w < 0) continue;
      const float term = o.length - de;
      std::atomic<float>& slot = nearest[static_cast<std::size_t>(w)];
      float current = slot.load(std::memory_order_relaxed);
      while (term < current && !slot.compare_exchange_weak(current, term, std::memory_order_relaxed)) {
      }
    }
  });
  std::vector<float> signed_depth(wall.size());
  for (std::size_t w = 0; w < wall.size(); ++w) signed_depth[w] = nearest[w].load(std::memory_order_relaxed);

  // Signed depth below the surface in voxels (negative outside). Exterior: -d. Interior beyond the
  // wall: +d. Wall outside (S <= 0): -d, exact. Wall inside: d is the distance to the nearest
  // surface, which for a surface buried inside another component is not the boundary of the
  // union; S >= d bounds the distance to the surface the exterior sees, so take max(d, S - 1/2)
  // (d itself where the two agree up to the lateral error of S).
  std::vector<float> depth(static_cast<std::size_t>(total));
  for (std::size_t v = 0; v < depth.size(); ++v) depth[v] = label[v] == Exterior ? -distance[v] : distance[v];
  for (std::size_t w = 0; w < wall.size(); ++w) {
    const float d = distance[wall[w]];
    depth[wall[w]] = signed_depth[w] > 0.0f ? std::max(d, signed_depth[w] - 0.5f) : -d;
  }

  // How much of the surface encloses something: the fraction of surface voxels (d < 1/2) with a
  // voxel at least half a voxel deep among their 26 neighbours. About 1 for a closed surface
  // (less only where the solid is thinner than a voxel); about 0 where the outside has flooded
  // in, whatever small pockets stay sealed.
  long surface_voxels = 0, enclosing_voxels = 0;
  for (std::size_t w = 0; w < wall.size(); ++w) {
    const std::size_t v = wall[w];
    if (!(distance[v] < 0.5f)) continue;
    ++surface_voxels;
    const int i = static_cast<int>(v % static_cast<std::size_t>(n.x()));
    const int j = static_cast<int>((v / static_cast<std::size_t>(n.x())) % static_cast<std::size_t>(n.y()));
    const int k = static_cast<int>(v / static_cast<std::size_t>(stride_z));
    bool encloses = false;
    for (int c = std::max(0, k - 1); c <= std::min(n.z() - 1, k + 1) && !encloses; ++c)
      for (int b = std::max(0, j - 1); b <= std::min(n.y() - 1, j + 1) && !encloses; ++b)
        for (int a = std::max(0, i - 1); a <= std::min(n.x() - 1, i + 1) && !encloses; ++a)
          encloses = depth[at(a, b, c)] >= 0.5f;
    if (encloses) ++enclosing_voxels;
  }
  const double enclosing = surface_voxels > 0 ? static_cast<double>(enclosing_voxels) / surface_voxels : 0.0;

  // Samples: each voxel is sampled at k^3 points of a k times finer grid (offsets (a + 1/2) / k - 1/2
  // voxel), each weighted by the inside fraction of its sub-voxel, clamp(1/2 + k depth, 0, 1), the
  // depth interpolated trilinearly between voxel centres. In grid order, so deterministic.
  // Voxels more than a voxel deep (or outside) have all their sub-samples wholly in (or out):
  // depth is 1-Lipschitz and a sub-sample is within half a voxel of its voxel's centre.
  for (float& d : depth) d = std::clamp(d, static_cast<float>(-r - 3.0), static_cast<float>(r + 3.0));
  const int k = options.subsamples;
  const auto depth_at = [&](long i, long j, long l) {
    i = std::clamp(i, 0L, static_cast<long>(n.x() - 1));
    j = std::clamp(j, 0L, static_cast<long>(n.y() - 1));
    l = std::clamp(l, 0L, static_cast<long>(n.z() - 1));
    return static_cast<double>(depth[at(static_cast<int>(i), static_cast<int>(j), static_cast<int>(l))]);
  };
  const auto interpolated_depth = [&](const Eigen::Vector3d& p) {  // p in grid coordinates
    const Eigen::Vector3d base = p.array().floor();
    const Eigen::Vector3d t = p - base;
    const long i = static_cast<long>(base.x()), j = static_cast<long>(base.y()), l = static_cast<long>(base.z());
    double value = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
      const int a = corner & 1, b = (corner >> 1) & 1, c = (corner >> 2) & 1;
      value += (a ? t.x() : 1.0 - t.x()) * (b ? t.y() : 1.0 - t.y()) * (c ? t.z() : 1.0 - t.z()) *
               depth_at(i + a, j + b, l + c);
    }
    return value;
  };
  std::vector<Eigen::Vector3d> points;
  std::vector<double> weights;
  const auto sampled = static_cast<std::size_t>(std::count_if(depth.begin(), depth.end(), [](float d) { return d >= -1.0f; }));
  points.reserve(sampled * static_cast<std::size_t>(k * k * k));
  weights.reserve(points.capacity());
  Eigen::Index inside = 0;
  for (std::size_t v = 0; v < depth.size(); ++v) {
    if (depth[v] < -1.0f) continue;
    if (depth[v] >= 0.5f) ++inside;  // wholly inside: a leak leaves none (only voxels on the surface)
    const long i = static_cast<long>(v % static_cast<std::size_t>(n.x()));
    const long j = static_cast<long>((v / static_cast<std::size_t>(n.x())) % static_cast<std::size_t>(n.y()));
    const long l = static_cast<long>(v / static_cast<std::size_t>(stride_z));
    const Eigen::Vector3d centre(static_cast<double>(i), static_cast<double>(j), static_cast<double>(l));
    for (int c = 0; c < k; ++c)
      for (int b = 0; b < k; ++b)
        for (int a = 0; a < k; ++a) {
          const Eigen::Vector3d p =
              centre + Eigen::Vector3d((a + 0.5) / k - 0.5, (b + 0.5) / k - 0.5, (c + 0.5) / k - 0.5);
          const double weight = depth[v] >= 1.0f ? 1.0 : std::clamp(0.5 + k * interpolated_depth(p), 0.0, 1.0);
          if (!(weight > 0.0)) continue;
          points.push_back((p + first.cast<double>()) * dx);
          weights.push_back(weight);
        }
  }
  if (inside == 0 || enclosing < options.min_enclosing_fraction) {
    std::ostringstream message;
    message << "voxelization found no interior at voxel size " << dx << " (";
    if (inside == 0)
      message << "no voxel is inside";
    else
      message << "only " << std::lround(100.0 * enclosing) << "% of the surface encloses any volume";
    message << "): the surface is not closed (an open surface, or a hole wider than about " << 2.0 * r
            << " voxels lets the outside flood in); a larger hole_closing radius or fewer voxels across seals larger "
               "holes";
    throw NumericalError(message.str());
  }
  VolumeSamples samples;
  samples.voxel_size = dx;
  samples.subsamples = k;
  samples.inside_voxels = inside;
  samples.enclosing_fraction = enclosing;
  samples.points.resize(static_cast<Eigen::Index>(points.size()), 3);
  samples.weights = Eigen::Map<const Eigen::VectorXd>(weights.data(), static_cast<Eigen::Index>(weights.size()));
  for (std::size_t s = 0; s < points.size(); ++s)
    samples.points.row(static_cast<Eigen::Index>(s)) = points[s].transpose();
  return samples;
}

}  // namespace seqsim
