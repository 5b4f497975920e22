#include "seqsim/descriptors/shape_histogram.hpp"

#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/descriptors/frame_volume.hpp"
#include "seqsim/descriptors/sampled_histogram.hpp"
#include "seqsim/geometry/surface_sampler.hpp"

namespace seqsim {

WeightedPoints surface_points(const FrameContext& frame, int samples, std::uint64_t stream) {
  if (!(frame.total_area() > 0.0)) throw NumericalError("surface sampling: the surface has zero area");
  const SurfaceSampler sampler(frame.mesh(), frame.face_areas());
  WeightedPoints out;
  out.points.resize(samples, 3);
  constexpr int chunk_size = 1 << 15;  // fixed chunks, one generator each
  const int chunks = (samples + chunk_size - 1) / chunk_size;
  tbb::parallel_for(0, chunks, [&](int chunk) {
    Rng rng(derive_seed(frame.seed(), 0, stream, static_cast<std::uint64_t>(chunk)));
    const int first = chunk * chunk_size, last = std::min(samples, first + chunk_size);
    for (int k = first; k < last; ++k) out.points.row(k) = sampler.sample(rng).transpose();
  });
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
  const double r = p.norm();
  if (!(r > 0.0)) return 0;
  const int shell = clamped_bin(r, grid_.outer_radius, grid_.shells);
  // acos is decreasing: the polar bin counts the edges whose cosine is at least p_z / r. From a
  // table's count for z's cell, corrected by the edges next to it either way: exact whatever
  // the rounding of the cell (and without a binary search's unpredictable branches).
  const double z = std::clamp(p[2] / r, -1.0, 1.0);
  const int edges = static_cast<int>(polar_edges_.size());
  int polar = polar_start_[static_cast<std::size_t>(std::clamp(static_cast<int>((z + 1.0) * (0.5 * polar_cells)), 0, polar_cells - 1))];
  while (polar < edges && polar_edges_[static_cast<std::size_t>(polar)] >= z) ++polar;
  while (polar > 0 && polar_edges_[static_cast<std::size_t>(polar - 1)] < z) --polar;
  const int n = grid_.azimuth_bins;
  const double x = p[0], y = p[1];
  if (x == 0.0 && y == 0.0) return grid_.index(shell, polar, 0);  // atan2(0, 0) = 0
  if (n <= 2) {  // edges half a turn apart or more: the sector test below needs less
    double angle = std::atan2(y, x);
    if (angle < 0.0) angle += 2.0 * M_PI;
    return grid_.index(shell, polar, std::clamp(static_cast<int>(angle * (n / (2.0 * M_PI))), 0, n - 1));
  }
  // Estimate: atan of the smaller over the larger magnitude by a cubic-in-t^2 polynomial (error
  // below 1e-4 rad), unfolded to [0, 2 pi); any error under a bin width is corrected below.
  const double ax = std::abs(x), ay = std::abs(y);
  const double t = std::min(ax, ay) / std::max(ax, ay), s = t * t;
  double angle = ((-0.0464964749 * s + 0.15931422) * s - 0.327622764) * s * t + t;
  if (ay > ax) angle = 0.5 * M_PI - angle;
  if (x < 0.0) angle = M_PI - angle;
  if (y < 0.0) angle = 2.0 * M_PI - angle;
  int k = std::clamp(static_cast<int>(angle * (n / (2.0 * M_PI))), 0, n - 1);
  // p is in sector k when it is on or left of edge k and right of edge k + 1.
  const auto left_of = [&](int edge) { return edge_x_[static_cast<std::size_t>(edge)] * y - edge_y_[static_cast<std::size_t>(edge)] * x >= 0.0; };
  if (!left_of(k)) k = k == 0 ? n - 1 : k - 1;
  else if (left_of(k + 1)) k = k + 1 == n ? 0 : k + 1;
  return grid_.index(shell, polar, k);
}

namespace {

/// Sums weights into bins found by \p bin_of in parallel; summation in point order keeps the
/// result independent of scheduling.
template <class BinOf>
Eigen::VectorXd accumulate(const WeightedPoints& points, Eigen::Index bins, BinOf bin_of) {
  const Eigen::Index n = points.points.rows();
  std::vector<Eigen::Index> bin(static_cast<std::size_t>(n));
  tbb::parallel_for(Eigen::Index{0}, n, [&](Eigen::Index i) {
    bin[static_cast<std::size_t>(i)] = bin_of(points.points.row(i).transpose() - points.centre);
  });
  Eigen::VectorXd histogram = Eigen::VectorXd::Zero(bins);
  for (Eigen::Index i = 0; i < n; ++i) histogram[bin[static_cast<std::size_t>(i)]] += points.weights[i];
  const double total = histogram.sum();
  if (!(total > 0.0)) throw NumericalError("shape histogram: no samples");
  return histogram / total;
}

}  // namespace

Eigen::VectorXd spherical_histogram(const WeightedPoints& points, const SphericalAxes& axes,
                                    const SphericalGrid& grid) {
  const SphericalBinner binner(grid);
  return accumulate(points, grid.size(), [&](const Eigen::Vector3d& d) { return binner.bin(axes * d); });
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
