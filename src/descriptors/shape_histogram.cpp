#include "seqsim/descriptors/shape_histogram.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/descriptors/frame_volume.hpp"
#include "seqsim/descriptors/sampled_histogram.hpp"
#include "seqsim/geometry/surface_sampler.hpp"

namespace seqsim {

namespace {

/// Points per chunk of surface_points (each chunk drawn by one generator of its own).
constexpr int surface_point_chunk = 1 << 15;

[[noreturn]] void throw_zero_area_sampling() {
  throw NumericalError("surface sampling: the surface has zero area");
}

/// Draws the points surface_points(frame, samples, stream) holds and calls visit(k, point) for
/// each, k its index: in parallel over pairs of chunks, each chunk's points in order by one task.
template <class Visit>
void visit_surface_points(const FrameContext& frame, int samples, std::uint64_t stream, const Visit& visit) {
  if (!(frame.total_area() > 0.0)) throw_zero_area_sampling();
  const SurfaceSampler sampler(frame.mesh(), frame.face_areas());
  const int chunks = (samples + surface_point_chunk - 1) / surface_point_chunk;
  // Two chunks per task, their draws interleaved: each generator is a chain of dependent steps,
  // and two chains keep the core busier than one (the same points as one chunk at a time).
  tbb::parallel_for(0, (chunks + 1) / 2, [&](int pair) {
    const int chunk = 2 * pair;
    Rng rng(derive_seed(frame.seed(), 0, stream, static_cast<std::uint64_t>(chunk)));
    Rng next_rng(derive_seed(frame.seed(), 0, stream, static_cast<std::uint64_t>(chunk + 1)));
    const int first = chunk * surface_point_chunk, last = std::min(samples, first + surface_point_chunk);
    const int next_first = last, next_last = std::min(samples, next_first + surface_point_chunk);
    const int together = std::min(last - first, next_last - next_first);
    for (int i = 0; i < together; ++i) {
      visit(first + i, sampler.sample(rng));
      visit(next_first + i, sampler.sample(next_rng));
    }
    for (int k = first + together; k < last; ++k) visit(k, sampler.sample(rng));
  });
}

}  // namespace

WeightedPoints surface_points(const FrameContext& frame, int samples, std::uint64_t stream) {
  WeightedPoints out;
  out.points.resize(samples, 3);
  visit_surface_points(frame, samples, stream,
                       [&](int k, const Eigen::Vector3d& point) { out.points.row(k) = point.transpose(); });
  out.weights = Eigen::VectorXd::Constant(samples, 1.0 / samples);
  out.centre = frame.surface_centroid();
  return out;
}

const WeightedPoints& shared_surface_points(const FrameContext& frame, int samples) {
  return frame.product<WeightedPoints>("surface-points:" + std::to_string(samples),
                                       [&] { return surface_points(frame, samples, hash_name("surface-points")); });
}

void describe(ParameterList& list, VolumeSamplingParameters& volume) {
  list.integer("voxels", volume.voxels, Range::between(4, 1024),
               "voxels across the largest side of the run's first-frame bounding box (issue 4: 64); interior "
               "voxels from OpenVDB distances and an exterior flood fill, weighted by their inside fraction");
  list.integer("subsamples", volume.subsamples, Range::between(1, 8),
               "samples per voxel and axis (seqsim choice, 3: 27 per voxel; 1 = voxel centres, whose spherical "
               "histograms change 4x more when the shape moves by a fraction of a voxel)");
  list.real("hole_closing", volume.hole_closing, Range::between(0, 8),
            "extra wall thickness in voxels sealing holes up to 2 (hole_closing + 0.87) voxels wide, and filling "
            "gaps as narrow (seqsim choice: 0, as OpenVDB's signed conversion)");
}

WeightedPoints volume_points(const FrameContext& frame, const VolumeSamplingParameters& parameters) {
  const VolumeSamples& volume = frame_volume(frame, parameters);
  WeightedPoints out;
  out.points = volume.points;
  out.weights = volume.weights / volume.weights.sum();
  out.centre = out.points.transpose() * out.weights;
  return out;
}

WeightedPoints rotated_about_centre(const WeightedPoints& points, const Eigen::Matrix3d& R) {
  WeightedPoints out;
  out.points =
      ((points.points.rowwise() - points.centre.transpose()) * R.transpose()).rowwise() + points.centre.transpose();
  out.weights = points.weights;
  out.centre = points.centre;
  return out;
}

SphericalAxes up_axes(Axis up) {
  const int up_axis = axis_index(up);
  SphericalAxes axes = SphericalAxes::Zero();
  // Cyclic order (a, b, u) = (u+1, u+2, u) keeps the frame right-handed.
  axes(0, (up_axis + 1) % 3) = 1.0;
  axes(1, (up_axis + 2) % 3) = 1.0;
  axes(2, up_axis) = 1.0;
  return axes;
}

SphericalAxes principal_axes(const WeightedPoints& points) {
  const Eigen::Index n = points.points.rows();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d d = points.points.row(i).transpose() - points.centre;
    covariance.noalias() += points.weights[i] * d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);  // ascending eigenvalues
  Eigen::Vector3d u = solver.eigenvectors().col(2), a = solver.eigenvectors().col(1);
  double skew_u = 0.0, skew_a = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d d = points.points.row(i).transpose() - points.centre;
    const double x = d.dot(u), y = d.dot(a);
    skew_u += points.weights[i] * x * x * x;
    skew_a += points.weights[i] * y * y * y;
  }
  if (skew_u < 0.0) u = -u;
  if (skew_a < 0.0) a = -a;
  SphericalAxes axes;
  axes.row(0) = a.transpose();
  axes.row(1) = u.cross(a).transpose();
  axes.row(2) = u.transpose();
  return axes;
}

const SphericalAxes& shared_surface_axes(const FrameContext& frame, int samples) {
  return frame.product<SphericalAxes>("surface-principal-axes:" + std::to_string(samples),
                                      [&] { return principal_axes(shared_surface_points(frame, samples)); });
}

Eigen::Index SphericalGrid::bin(const Eigen::Vector3d& d, const SphericalAxes& axes) const {
  const Eigen::Vector3d p = axes * d;
  const double r = p.norm();
  if (!(r > 0.0)) return 0;
  const int shell = clamped_bin(r, outer_radius, shells);
  const double polar_angle = std::acos(std::clamp(p[2] / r, -1.0, 1.0));
  const int polar = std::min(polar_bins - 1, static_cast<int>(polar_angle * (polar_bins / M_PI)));
  double azimuth_angle = std::atan2(p[1], p[0]);
  if (azimuth_angle < 0.0) azimuth_angle += 2.0 * M_PI;
  const int azimuth = std::clamp(static_cast<int>(azimuth_angle * (azimuth_bins / (2.0 * M_PI))), 0, azimuth_bins - 1);
  return index(shell, polar, azimuth);
}

SphericalBinner::SphericalBinner(const SphericalGrid& grid) : grid_(grid) {
  // The lanes convert scaled radii to shells without a NaN check: the radius must be a number.
  if (!(grid.outer_radius > 0.0 && std::isfinite(grid.outer_radius)))
    throw NumericalError("spherical histogram: the outer radius must be positive and finite (got " +
                         std::to_string(grid.outer_radius) + ")");
  if (grid.shells < 1 || grid.polar_bins < 1 || grid.azimuth_bins < 1)
    throw NumericalError("spherical histogram: shells, polar and azimuth bins must be at least 1");
  for (int k = 1; k < grid.polar_bins; ++k) polar_edges_.push_back(std::cos(k * M_PI / grid.polar_bins));
  for (int c = 0; c < polar_cells; ++c) {
    const double upper = -1.0 + 2.0 * (c + 1) / polar_cells;
    polar_start_.push_back(static_cast<int>(std::count_if(polar_edges_.begin(), polar_edges_.end(),
                                                          [upper](double edge) { return edge >= upper; })));
  }
  for (int k = 0; k <= grid.azimuth_bins; ++k) {
    const double angle = 2.0 * M_PI * k / grid.azimuth_bins;
    edge_x_.push_back(k == grid.azimuth_bins ? 1.0 : std::cos(angle));
    edge_y_.push_back(k == grid.azimuth_bins ? 0.0 : std::sin(angle));
  }
}

Eigen::Index SphericalBinner::bin(const Eigen::Vector3d& p) const {
  double x[lanes] = {p[0]}, y[lanes] = {p[1]}, z[lanes] = {p[2]};
  Eigen::Index out[lanes];
  bin_lanes(x, y, z, out);
  return out[0];
}

namespace {
// GCC's vector extensions: one value per lane, compiled to the widest vectors the target has
// (one AVX-512 register, two AVX2 registers, ...). A comparison gives -1 (true) or 0 per lane.
using LaneDoubles = double __attribute__((vector_size(SphericalBinner::lanes * sizeof(double))));
using LaneMasks = std::int64_t __attribute__((vector_size(SphericalBinner::lanes * sizeof(std::int64_t))));
using LaneInts = std::int32_t __attribute__((vector_size(SphericalBinner::lanes * sizeof(std::int32_t))));

LaneDoubles clamp_lanes(LaneDoubles v, double lo, double hi) {  // std::clamp in each lane
  v = v < lo ? lo : v;
  return hi < v ? hi : v;
}
}  // namespace

void SphericalBinner::bin_lanes(const double* px, const double* py, const double* pz, Eigen::Index* out) const {
  // Selects instead of branches on the values; a lane whose offset is 0 (or not a number) gets bin 0.
  LaneDoubles x, y, z;
  std::memcpy(&x, px, sizeof x);
  std::memcpy(&y, py, sizeof y);
  std::memcpy(&z, pz, sizeof z);
  LaneDoubles r = x * x + y * y + z * z;
  for (int l = 0; l < lanes; ++l) r[l] = std::sqrt(r[l]);
  const LaneMasks valid = r > 0.0;
  r = valid ? r : 1.0;
  // clamped_bin(r, outer_radius, shells) for a positive r (+inf goes to the last shell).
  const LaneInts shell = __builtin_convertvector(
      clamp_lanes(r / grid_.outer_radius * static_cast<double>(grid_.shells), 0.0, grid_.shells - 1.0), LaneInts);
  LaneDoubles cosine = clamp_lanes(z / r, -1.0, 1.0);
  cosine = cosine == cosine ? cosine : 0.0;  // not a number only for an infinite offset
  // acos is decreasing: the polar bin is the number of edges whose cosine is at least p_z / r.
  // With few edges count them all; with many start from the table's count for the cosine's cell
  // and correct it.
  const int edges = static_cast<int>(polar_edges_.size());
  LaneInts polar;
  if (edges <= 32) {
    LaneMasks count = {};
    for (int e = 0; e < edges; ++e) count -= polar_edges_[static_cast<std::size_t>(e)] >= cosine;
    polar = __builtin_convertvector(count, LaneInts);
  } else {
    for (int l = 0; l < lanes; ++l) {
      int count = polar_start_[static_cast<std::size_t>(
          std::clamp(static_cast<int>((cosine[l] + 1.0) * (0.5 * polar_cells)), 0, polar_cells - 1))];
      while (count < edges && polar_edges_[static_cast<std::size_t>(count)] >= cosine[l]) ++count;
      while (count > 0 && polar_edges_[static_cast<std::size_t>(count - 1)] < cosine[l]) --count;
      polar[l] = count;
    }
  }
  const int n = grid_.azimuth_bins;
  const LaneInts on_axis = __builtin_convertvector(x == 0.0 && y == 0.0, LaneInts);  // azimuth 0, as atan2(0, 0)
  LaneInts azimuth;
  if (n <= 2) {  // edges half a turn apart or more: the sector test below needs less
    for (int l = 0; l < lanes; ++l) {
      double angle = on_axis[l] ? 0.0 : std::atan2(y[l], x[l]);
      if (angle < 0.0) angle += 2.0 * M_PI;
      azimuth[l] = std::clamp(static_cast<int>(angle * (n / (2.0 * M_PI))), 0, n - 1);
    }
  } else {
    // Estimate: atan of the smaller over the larger magnitude by a cubic-in-t^2 polynomial (error
    // below 1e-4 rad), unfolded to [0, 2 pi); any error under a bin width is corrected below.
    const LaneDoubles ax = x < 0.0 ? -x : x, ay = y < 0.0 ? -y : y;
    const LaneDoubles larger = ax < ay ? ay : ax, smaller = ay < ax ? ay : ax;
    const LaneDoubles t = smaller / (larger > 0.0 ? larger : 1.0), s = t * t;
    LaneDoubles angle = ((-0.0464964749 * s + 0.15931422) * s - 0.327622764) * s * t + t;
    angle = ay > ax ? 0.5 * M_PI - angle : angle;
    angle = x < 0.0 ? M_PI - angle : angle;
    angle = y < 0.0 ? 2.0 * M_PI - angle : angle;
    angle = angle == angle ? angle : 0.0;  // not a number only for infinite x and y: no UB below
    LaneInts k = __builtin_convertvector(angle * (n / (2.0 * M_PI)), LaneInts);
    k = k < 0 ? 0 : k;
    k = k > n - 1 ? n - 1 : k;
    // p is in sector k when it is on or left of edge k and right of edge k + 1.
    LaneDoubles ex, ey, ex_next, ey_next;
    for (int l = 0; l < lanes; ++l) {
      const auto edge = static_cast<std::size_t>(k[l]);
      ex[l] = edge_x_[edge], ey[l] = edge_y_[edge], ex_next[l] = edge_x_[edge + 1], ey_next[l] = edge_y_[edge + 1];
    }
    const LaneInts left_of_k = __builtin_convertvector(ex * y - ey * x >= 0.0, LaneInts);
    const LaneInts left_of_next = __builtin_convertvector(ex_next * y - ey_next * x >= 0.0, LaneInts);
    const LaneInts before = k == 0 ? n - 1 : k - 1, after = k + 1 == n ? 0 : k + 1;
    azimuth = left_of_k ? (left_of_next ? after : k) : before;
    azimuth = on_axis ? 0 : azimuth;
  }
  for (int l = 0; l < lanes; ++l)
    out[l] = valid[l] ? grid_.index(shell[l], polar[l], azimuth[l]) : 0;
}

namespace {

/// The weights summed into their points' bins in point order (independent of how the bins were
/// found), normalised.
Eigen::VectorXd weighted_histogram(const std::vector<Eigen::Index>& bin, const Eigen::VectorXd& weights,
                                   Eigen::Index bins) {
  Eigen::VectorXd histogram = Eigen::VectorXd::Zero(bins);
  for (std::size_t i = 0; i < bin.size(); ++i) histogram[bin[i]] += weights[static_cast<Eigen::Index>(i)];
  const double total = histogram.sum();
  if (!(total > 0.0)) throw NumericalError("shape histogram: no samples");
  return histogram / total;
}

/// Sums weights into bins found by \p bin_of in parallel.
template <class BinOf>
Eigen::VectorXd accumulate(const WeightedPoints& points, Eigen::Index bins, BinOf bin_of) {
  const Eigen::Index n = points.points.rows();
  std::vector<Eigen::Index> bin(static_cast<std::size_t>(n));
  tbb::parallel_for(Eigen::Index{0}, n, [&](Eigen::Index i) {
    bin[static_cast<std::size_t>(i)] = bin_of(points.points.row(i).transpose() - points.centre);
  });
  return weighted_histogram(bin, points.weights, bins);
}

}  // namespace

Eigen::VectorXd spherical_histogram(const WeightedPoints& points, const SphericalAxes& axes,
                                    const SphericalGrid& grid) {
  const SphericalBinner binner(grid);
  constexpr int lanes = SphericalBinner::lanes;
  const Eigen::Index n = points.points.rows();
  std::vector<Eigen::Index> bin(static_cast<std::size_t>(n));
  // Bins in groups of `lanes` points (the last group padded with offset 0, bin 0, not counted).
  const Eigen::Index groups = (n + lanes - 1) / lanes;
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, groups, 512), [&](const tbb::blocked_range<Eigen::Index>& range) {
    double x[lanes], y[lanes], z[lanes];
    Eigen::Index out[lanes];
    for (Eigen::Index g = range.begin(); g < range.end(); ++g) {
      const Eigen::Index first = g * lanes, count = std::min<Eigen::Index>(lanes, n - first);
      for (int l = 0; l < lanes; ++l) {
        Eigen::Vector3d p = Eigen::Vector3d::Zero();
        if (l < count) {
          const Eigen::Vector3d d = points.points.row(first + l).transpose() - points.centre;
          p = axes * d;
        }
        x[l] = p[0], y[l] = p[1], z[l] = p[2];
      }
      binner.bin_lanes(x, y, z, out);
      for (Eigen::Index l = 0; l < count; ++l) bin[static_cast<std::size_t>(first + l)] = out[l];
    }
  });
  return weighted_histogram(bin, points.weights, grid.size());
}

Eigen::VectorXd shell_histogram(const WeightedPoints& points, double outer, int shells) {
  return accumulate(points, shells, [&](const Eigen::Vector3d& d) { return clamped_bin(d.norm(), outer, shells); });
}

void describe(ParameterList& list, SphericalBinParameters& bins, bool spherical) {
  list.integer("shells", bins.shells, Range::at_least(1), "shells Ns (temporal-sequence paper 5.1.3: Ns = 10)");
  if (spherical)
    list.integer("polar_bins", bins.polar_bins, Range::between(1, 360),
                 "polar bins Nb; the azimuth gets 2 Nb (paper 5.1.3: Nb = 20, 9 degree bins)");
  list.real("radius", bins.radius, Range::positive(),
            "outer radius in units of L = run length unit (first frame's centroid-ball diameter); the outermost "
            "shell also holds everything beyond");
}

SphericalGrid spherical_grid(const SphericalBinParameters& bins, double length) {
  return SphericalGrid{bins.shells, bins.polar_bins, 2 * bins.polar_bins, bins.radius * length};
}

}  // namespace seqsim
