#include "seqsim/geometry/voxelization.hpp"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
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

// GCC's vector extensions: sixteen voxels of a row, one per lane, compiled to the widest vectors
// the target has. A comparison gives -1 (true) or 0 per lane.
constexpr int distance_lanes = 16;
using LaneFloats = float __attribute__((vector_size(distance_lanes * sizeof(float))));
using LaneMasks = std::int32_t __attribute__((vector_size(distance_lanes * sizeof(std::int32_t))));

LaneFloats clamp01(LaneFloats t) {
  t = t < 0.0f ? 0.0f : t;
  return t > 1.0f ? 1.0f : t;
}

/// One triangle in grid coordinates, with what the distance kernel needs.
struct GridTriangle {
  float a[3], b[3], c[3];
  float e[3][3];         // edges b - a, c - b, a - c
  float inverse[3];      // 1 / |edge|^2, 0 for an edge of zero length
  float inward[3][3];    // normal x edge: towards the inside of the triangle from each edge
  float unit_normal[3];  // zero for a triangle of zero area
  bool flat;             // zero area: only the edges count
  float centre[3], radius;
};

GridTriangle grid_triangle(const Eigen::Vector3d& A, const Eigen::Vector3d& B, const Eigen::Vector3d& C) {
  GridTriangle t{};
  const Eigen::Vector3d corners[3] = {A, B, C};
  const Eigen::Vector3d edges[3] = {B - A, C - B, A - C};
  const Eigen::Vector3d normal = edges[0].cross(C - A);
  const double area2 = normal.norm();
  const double longest2 = std::max({edges[0].squaredNorm(), edges[1].squaredNorm(), edges[2].squaredNorm()});
  // A sliver narrower than 1e-6 of its longest edge is measured by its edges alone (exact to its
  // width); this also keeps the unit vectors below away from cancellation.
  t.flat = !(area2 > 1e-12 * longest2);
  const Eigen::Vector3d centre = (A + B + C) / 3.0;
  double radius = 0.0;
  for (int k = 0; k < 3; ++k) {
    radius = std::max(radius, (corners[k] - centre).norm());
    const double squared = edges[k].squaredNorm();
    t.inverse[k] = squared > 0.0 ? static_cast<float>(1.0 / squared) : 0.0f;
    // Unit vectors (normal x edge has length 2 area |edge|, which underflows float for a
    // triangle of tiny edges).
    const Eigen::Vector3d inward =
        t.flat ? Eigen::Vector3d::Zero() : Eigen::Vector3d((normal / area2).cross(edges[k] / std::sqrt(squared)));
    for (int d = 0; d < 3; ++d) {
      t.e[k][d] = static_cast<float>(edges[k][d]);
      t.inward[k][d] = static_cast<float>(inward[d]);
    }
  }
  for (int d = 0; d < 3; ++d) {
    t.a[d] = static_cast<float>(A[d]);
    t.b[d] = static_cast<float>(B[d]);
    t.c[d] = static_cast<float>(C[d]);
    t.unit_normal[d] = t.flat ? 0.0f : static_cast<float>(normal[d] / area2);
    t.centre[d] = static_cast<float>(centre[d]);
  }
  t.radius = static_cast<float>(radius);
  return t;
}

/// Squared distances from the points (x[l], y, z) to the triangle: the distance to its plane where
/// the point projects inside it, else the least distance to its three edges.
LaneFloats squared_distance(const GridTriangle& t, LaneFloats x, float y, float z) {
  const float* corner[3] = {t.a, t.b, t.c};
  LaneFloats nearest_edge;
  LaneMasks inside = t.flat ? LaneMasks{} : LaneMasks{} - 1;
  for (int k = 0; k < 3; ++k) {
    const LaneFloats px = x - corner[k][0];
    const float py = y - corner[k][1], pz = z - corner[k][2];
    const LaneFloats s = clamp01((px * t.e[k][0] + (py * t.e[k][1] + pz * t.e[k][2])) * t.inverse[k]);
    const LaneFloats qx = px - s * t.e[k][0], qy = py - s * t.e[k][1], qz = pz - s * t.e[k][2];
    const LaneFloats edge = qx * qx + qy * qy + qz * qz;
    nearest_edge = k == 0 ? edge : (edge < nearest_edge ? edge : nearest_edge);
    inside &= px * t.inward[k][0] + (py * t.inward[k][1] + pz * t.inward[k][2]) >= 0.0f;
  }
  const LaneFloats px = x - t.a[0];
  const float py = y - t.a[1], pz = z - t.a[2];
  const LaneFloats height = px * t.unit_normal[0] + (py * t.unit_normal[1] + pz * t.unit_normal[2]);
  const LaneFloats plane = height * height;
  return inside ? (plane < nearest_edge ? plane : nearest_edge) : nearest_edge;
}

enum Label : std::uint8_t { Unknown = 0, Wall = 1, Exterior = 2 };

}  // namespace

std::vector<float> unsigned_distance_band(const TriangleSoup& mesh, const VoxelGrid& grid, float band) {
  const Eigen::Vector3i n = grid.size;
  const long total = static_cast<long>(n.x()) * n.y() * n.z();
  std::vector<float> distance(static_cast<std::size_t>(std::max(total, 0L)), band);
  if (total <= 0 || mesh.F.rows() == 0) return distance;
  // Triangles in grid coordinates (voxel units from the grid's first voxel centre), where float
  // keeps about 1e-5 voxel at 64 voxels across and 1e-4 at the largest grids accepted.
  std::vector<GridTriangle> triangles(static_cast<std::size_t>(mesh.F.rows()));
  const Eigen::Vector3d origin = grid.origin.cast<double>();
  const auto corner = [&](Eigen::Index f, int k) -> Eigen::Vector3d {
    return mesh.V.row(mesh.F(f, k)).transpose() / grid.voxel_size - origin;
  };
  tbb::parallel_for(Eigen::Index{0}, mesh.F.rows(), [&](Eigen::Index f) {
    triangles[static_cast<std::size_t>(f)] = grid_triangle(corner(f, 0), corner(f, 1), corner(f, 2));
  });
  // Squared distances in rows padded by a vector's width, so that the last lanes of a row's last
  // vector land in the padding (their values are true distances of points beyond the row, and
  // are dropped) and never in the next row.
  const long stride = n.x() + distance_lanes;
  std::vector<float> squared(static_cast<std::size_t>(stride * n.y() * n.z()), band * band);
  // Slabs of z layers in parallel, each with the triangles whose ball reaches it: no two threads
  // write one voxel.
  constexpr int slab = 4;
  const int slabs = (n.z() + slab - 1) / slab;
  std::vector<std::vector<int>> in_slab(static_cast<std::size_t>(slabs));
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const GridTriangle& t = triangles[f];
    const float reach = t.radius + band;
    const int low = std::max(0, static_cast<int>(std::ceil(t.centre[2] - reach)));
    const int high = std::min(n.z() - 1, static_cast<int>(std::floor(t.centre[2] + reach)));
    for (int s = low / slab; s <= high / slab && low <= high; ++s) in_slab[static_cast<std::size_t>(s)].push_back(static_cast<int>(f));
  }
  LaneFloats lane_offset;
  for (int l = 0; l < distance_lanes; ++l) lane_offset[l] = static_cast<float>(l);
  tbb::parallel_for(0, slabs, [&](int s) {
    const int z_first = s * slab, z_last = std::min(n.z() - 1, z_first + slab - 1);
    for (const int f : in_slab[static_cast<std::size_t>(s)]) {
      const GridTriangle& t = triangles[static_cast<std::size_t>(f)];
      // The voxels within band of the triangle lie in the ball of radius radius + band about its
      // centre (every point of the triangle is within radius of the centre).
      const float reach = t.radius + band, reach2 = reach * reach;
      const int k_low = std::max(z_first, static_cast<int>(std::ceil(t.centre[2] - reach)));
      const int k_high = std::min(z_last, static_cast<int>(std::floor(t.centre[2] + reach)));
      for (int k = k_low; k <= k_high; ++k) {
        const float dz = static_cast<float>(k) - t.centre[2];
        const float across = reach2 - dz * dz;
        if (!(across >= 0.0f)) continue;
        const float ry = std::sqrt(across);
        const int j_low = std::max(0, static_cast<int>(std::ceil(t.centre[1] - ry)));
        const int j_high = std::min(n.y() - 1, static_cast<int>(std::floor(t.centre[1] + ry)));
        for (int j = j_low; j <= j_high; ++j) {
          const float dy = static_cast<float>(j) - t.centre[1];
          const float along = across - dy * dy;
          if (!(along >= 0.0f)) continue;
          const float rx = std::sqrt(along);
          int i_low = std::max(0, static_cast<int>(std::ceil(t.centre[0] - rx)));
          int i_high = std::min(n.x() - 1, static_cast<int>(std::floor(t.centre[0] + rx)));
          // And within band of the triangle's plane (a voxel farther from the plane is farther
          // from the triangle): for a large triangle a slab much thinner than its ball.
          if (!t.flat && std::abs(t.unit_normal[0]) > 1e-3f) {
            const float offset = t.unit_normal[0] * t.a[0] - t.unit_normal[1] * (static_cast<float>(j) - t.a[1]) -
                                 t.unit_normal[2] * (static_cast<float>(k) - t.a[2]);
            const float slack = (band + 1e-3f) / std::abs(t.unit_normal[0]);
            const float centre_x = offset / t.unit_normal[0];
            i_low = std::max(i_low, static_cast<int>(std::ceil(centre_x - slack)));
            i_high = std::min(i_high, static_cast<int>(std::floor(centre_x + slack)));
          }
          float* row = squared.data() + (static_cast<long>(k) * n.y() + j) * stride;
          for (int i = i_low; i <= i_high; i += distance_lanes) {
            const LaneFloats d2 = squared_distance(t, lane_offset + static_cast<float>(i), static_cast<float>(j),
                                                   static_cast<float>(k));
            LaneFloats current;
            std::memcpy(&current, row + i, sizeof current);
            current = d2 < current ? d2 : current;
            std::memcpy(row + i, &current, sizeof current);
          }
        }
      }
    }
  });
  tbb::parallel_for(0, n.z(), [&](int k) {
    for (int j = 0; j < n.y(); ++j) {
      const float* row = squared.data() + (static_cast<long>(k) * n.y() + j) * stride;
      float* out = distance.data() + (static_cast<long>(k) * n.y() + j) * n.x();
      for (int i = 0; i < n.x(); ++i) out[i] = std::min(band, std::sqrt(row[i]));
    }
  });
  return distance;
}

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

  // Voxels are addressed with 32-bit coordinates: a frame far from the origin in voxel units (a
  // stray coordinate of 1e9 against a voxel of a few centimetres) has no valid index.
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

  // Unsigned distances in voxel units; x fastest.
  const auto at = [&](int i, int j, int k) {
    return static_cast<std::size_t>((static_cast<long>(k) * n.y() + j) * n.x() + i);
  };
  const std::vector<float> distance = unsigned_distance_band(mesh, VoxelGrid{dx, first, n}, band);
  std::vector<std::uint8_t> label(static_cast<std::size_t>(total), Unknown);
  for (std::size_t v = 0; v < label.size(); ++v)
    if (distance[v] <= r) label[v] = Wall;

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
