#include "seqsim/descriptors/spherical_histogram_rotation.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/descriptors/azimuth_rotation_search.hpp"

namespace seqsim {
namespace {

/// f = (180 / Nb) / step when that is a whole number, else 0.
int fine_per_coarse(const SphericalBinParameters& bins, double step) {
  const double coarse_degrees = 180.0 / bins.polar_bins;
  const double ratio = coarse_degrees / step;
  const long rounded = std::lround(ratio);
  if (rounded < 1 || rounded > 3600 || std::abs(ratio - static_cast<double>(rounded)) > 1e-6 * ratio) return 0;
  return static_cast<int>(rounded);
}

/// Integer tilt grid points (i, j), (0, 0) first.
std::vector<std::pair<int, int>> tilt_grid(const RotationSearchParameters& search) {
  std::vector<std::pair<int, int>> grid{{0, 0}};
  if (!(search.tilt_max > 0.0)) return grid;
  const double reach = search.tilt_max / search.tilt_step;
  const int n = static_cast<int>(std::floor(reach + 1e-9));
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      if ((i != 0 || j != 0) && i * i + j * j <= reach * reach + 1e-9) grid.emplace_back(i, j);
  return grid;
}

/// \throw NumericalError when a vector of \p size does not have \p layout's size.
void check_vector_size(const RotationHistogramLayout& layout, Eigen::Index size) {
  if (size != layout.total_size())
    throw NumericalError("rotation-searched histogram: a descriptor vector of size " + std::to_string(size) +
                         " does not match the parameters (size " + std::to_string(layout.total_size()) + ")");
}

const AzimuthRotationSearch& search_for(const RotationHistogramLayout& layout) {
  return azimuth_rotation_search(layout.rings, layout.coarse_bins, layout.fine_per_coarse);
}

}  // namespace

RotationHistogramLayout rotation_layout(const SphericalBinParameters& bins, const RotationSearchParameters& search) {
  RotationHistogramLayout layout;
  layout.rings = bins.shells * bins.polar_bins;
  layout.coarse_bins = 2 * bins.polar_bins;
  layout.fine_per_coarse = fine_per_coarse(bins, search.step);
  layout.tilts = static_cast<int>(tilt_grid(search).size());
  const AzimuthRotationSearch& fft = search_for(layout);
  layout.histogram_size = static_cast<Eigen::Index>(layout.rings) * layout.coarse_bins;
  layout.target_offset = layout.histogram_size;
  layout.target_size = fft.target_size();
  layout.query_offset = layout.target_offset + layout.target_size;
  layout.query_size = fft.query_size();
  return layout;
}

std::vector<Eigen::Matrix3d> tilt_rotations(const RotationSearchParameters& search, const SphericalAxes& axes) {
  std::vector<Eigen::Matrix3d> rotations;
  const Eigen::Vector3d a = axes.row(0).transpose(), b = axes.row(1).transpose(), u = axes.row(2).transpose();
  for (const auto& [i, j] : tilt_grid(search)) {
    if (i == 0 && j == 0) {
      rotations.push_back(Eigen::Matrix3d::Identity());
      continue;
    }
    const double length = std::hypot(static_cast<double>(i), static_cast<double>(j));
    const Eigen::Vector3d towards = (i * a + j * b) / length;
    // Rotating about u x towards by a positive angle moves u towards `towards`.
    rotations.push_back(
        Eigen::AngleAxisd(length * search.tilt_step * M_PI / 180.0, u.cross(towards).normalized()).toRotationMatrix());
  }
  return rotations;
}

Eigen::VectorXd rotation_histogram_vector(const WeightedPoints& points, const SphericalBinParameters& bins,
                                          const RotationSearchParameters& search, double length, Axis up_axis) {
  const RotationHistogramLayout layout = rotation_layout(bins, search);
  const AzimuthRotationSearch& fft = search_for(layout);
  const SphericalAxes axes = up_axes(up_axis);
  const SphericalGrid coarse_grid = spherical_grid(bins, length);
  SphericalGrid fine_grid = coarse_grid;
  fine_grid.azimuth_bins = fft.fine_bins();
  const Eigen::VectorXd fine = spherical_histogram(points, axes, fine_grid);

  Eigen::VectorXd out(layout.total_size());
  // The coarse histogram is the re-binned fine one, so that a frame is at distance 0 from itself.
  const int M = layout.coarse_bins, f = layout.fine_per_coarse, Nf = fft.fine_bins();
  for (int r = 0; r < layout.rings; ++r)
    for (int m = 0; m < M; ++m)
      out[static_cast<Eigen::Index>(r) * M + m] =
          fine.segment(static_cast<Eigen::Index>(r) * Nf + static_cast<Eigen::Index>(m) * f, f).sum();
  fft.make_target(fine.data(), out.data() + layout.target_offset);
  fft.make_query(out.data(), out.data() + layout.query_offset);
  const std::vector<Eigen::Matrix3d> tilts = tilt_rotations(search, axes);
  for (std::size_t t = 1; t < tilts.size(); ++t) {
    const Eigen::VectorXd tilted = spherical_histogram(rotated_about_centre(points, tilts[t]), axes, coarse_grid);
    fft.make_query(tilted.data(), out.data() + layout.query_offset + static_cast<Eigen::Index>(t) * layout.query_size);
  }
  return out;
}

double rotation_histogram_distance(ConstVectorRef a, ConstVectorRef b,
                                   const SphericalBinParameters& bins, const RotationSearchParameters& search,
                                   Metric metric) {
  const RotationHistogramLayout layout = rotation_layout(bins, search);
  if (a.size() != layout.total_size() || b.size() != layout.total_size())
    throw NumericalError("rotation-searched histogram: descriptor vectors of size " + std::to_string(a.size()) +
                         " and " + std::to_string(b.size()) + " do not match the parameters (size " +
                         std::to_string(layout.total_size()) + ")");
  const AzimuthRotationSearch& fft = search_for(layout);
  const auto query = [&](const ConstVectorRef& v, int t) {
    return v.data() + layout.query_offset + static_cast<Eigen::Index>(t) * layout.query_size;
  };
  const auto target = [&](const ConstVectorRef& v) { return v.data() + layout.target_offset; };

  if (metric == Metric::L2 && !search.brute_force) {
    double best = std::numeric_limits<double>::infinity();
    for (int t = 0; t < layout.tilts; ++t) {
      best = std::min(best, fft.min_squared_distance(query(a, t), target(b)));
      best = std::min(best, fft.min_squared_distance(query(b, t), target(a)));
    }
    return std::sqrt(best);
  }

  // Every shift one by one, on histograms recovered from the stored spectra.
  const Eigen::Index fine_size = static_cast<Eigen::Index>(layout.rings) * fft.fine_bins();
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXd fine(fine_size), coarse(layout.histogram_size), shifted(layout.histogram_size);
  for (const auto& [q, other] : {std::pair{&a, &b}, std::pair{&b, &a}}) {
    fft.fine_from_target(target(*other), fine.data());
    for (int t = 0; t < layout.tilts; ++t) {
      if (t == 0)
        coarse = q->head(layout.histogram_size);
      else
        fft.coarse_from_query(query(*q, t), coarse.data());
      if (metric == Metric::L2) {
        best = std::min(best, fft.min_squared_distance_brute_force(coarse.data(), fine.data()));
      } else {
        for (int s = 0; s < fft.fine_bins(); ++s) {
          fft.shifted_coarse(fine.data(), s, shifted.data());
          best = std::min(best, metric_distance(metric, coarse, shifted));
        }
      }
    }
  }
  return metric == Metric::L2 ? std::sqrt(std::max(0.0, best)) : best;
}

void rotation_histogram_distances(const std::vector<ConstVectorRef>& a, const std::vector<ConstVectorRef>& b,
                                  const SphericalBinParameters& bins, const RotationSearchParameters& search,
                                  Metric metric, double* out) {
  const std::size_t na = a.size(), nb = b.size();
  if (metric != Metric::L2 || search.brute_force) {
    for (std::size_t i = 0; i < na; ++i)
      for (std::size_t j = 0; j < nb; ++j) out[i * nb + j] = rotation_histogram_distance(a[i], b[j], bins, search, metric);
    return;
  }
  const RotationHistogramLayout layout = rotation_layout(bins, search);
  for (const auto* set : {&a, &b})
    for (const ConstVectorRef& v : *set) check_vector_size(layout, v.size());
  const AzimuthRotationSearch& fft = search_for(layout);
  const auto tilts = static_cast<std::size_t>(layout.tilts);
  // Every tilt's query of one set against the other set's targets: [vector][tilt][other vector].
  const auto measure = [&](const std::vector<ConstVectorRef>& queries_of, const std::vector<ConstVectorRef>& targets_of,
                           std::vector<double>& d2) {
    std::vector<const double*> queries, targets;
    for (const ConstVectorRef& v : queries_of)
      for (std::size_t t = 0; t < tilts; ++t)
        queries.push_back(v.data() + layout.query_offset + static_cast<Eigen::Index>(t) * layout.query_size);
    for (const ConstVectorRef& v : targets_of) targets.push_back(v.data() + layout.target_offset);
    d2.resize(queries.size() * targets.size());
    fft.min_squared_distances(queries.data(), static_cast<int>(queries.size()), targets.data(),
                              static_cast<int>(targets.size()), d2.data());
  };
  std::vector<double> ab, ba;
  measure(a, b, ab);  // ab[(i tilts + t) nb + j]
  measure(b, a, ba);  // ba[(j tilts + t) na + i]
  for (std::size_t i = 0; i < na; ++i)
    for (std::size_t j = 0; j < nb; ++j) {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t t = 0; t < tilts; ++t) {
        best = std::min(best, ab[(i * tilts + t) * nb + j]);
        best = std::min(best, ba[(j * tilts + t) * na + i]);
      }
      out[i * nb + j] = std::sqrt(best);
    }
}

Eigen::VectorXd rotation_histogram_bound_key(ConstVectorRef vector, const SphericalBinParameters& bins,
                                             const RotationSearchParameters& search) {
  const RotationHistogramLayout layout = rotation_layout(bins, search);
  check_vector_size(layout, vector.size());
  const AzimuthRotationSearch& fft = search_for(layout);
  std::vector<const double*> queries;
  for (int t = 0; t < layout.tilts; ++t)
    queries.push_back(vector.data() + layout.query_offset + static_cast<Eigen::Index>(t) * layout.query_size);
  Eigen::VectorXd key(fft.bound_key_size(layout.tilts));
  fft.make_bound_key(vector.data() + layout.target_offset, queries.data(), layout.tilts, key.data());
  return key;
}

double rotation_histogram_lower_bound(ConstVectorRef key_a, ConstVectorRef key_b,
                                      const SphericalBinParameters& bins, const RotationSearchParameters& search) {
  const RotationHistogramLayout layout = rotation_layout(bins, search);
  const AzimuthRotationSearch& fft = search_for(layout);
  const Eigen::Index size = fft.bound_key_size(layout.tilts);
  if (key_a.size() != size || key_b.size() != size)
    throw NumericalError("rotation-searched histogram: bound keys do not match the parameters");
  return std::sqrt(fft.squared_distance_lower_bound(key_a.data(), layout.tilts, key_b.data(), layout.tilts));
}

void describe(ParameterList& list, RotationSearchParameters& search) {
  list.real("step", search.step, Range::positive(),
            "rotation search step in degrees: fine azimuth bin width; a coarse bin (180 / polar_bins degrees) must be a "
            "whole number of steps (temporal-sequence paper 3.3: 1 degree)");
  list.real("tilt_max", search.tilt_max, Range::between(0, 90),
            "largest tilt of the up axis searched, degrees (0 = rotation about the up axis only, as adopted "
            "for people; paper 3.3 also searches the polar angle)");
  list.real("tilt_step", search.tilt_step, Range::positive(),
            "tilt grid spacing, degrees; tilt_max / tilt_step at most 12 (seqsim choice: each tilt adds one FFT "
            "product per pair)");
  list.boolean("brute_force", search.brute_force,
               "try every shift one by one (the paper's loop, for comparison) instead of FFT cross-correlation; same "
               "minimum");
}

void validate(const SphericalBinParameters& bins, const RotationSearchParameters& search) {
  if (fine_per_coarse(bins, search.step) == 0)
    throw OptionError("step must divide the coarse azimuth bin of 180 / polar_bins degrees into a whole number "
                      "(1 to 3600) of steps");
  if (search.tilt_max / search.tilt_step > 12.0)
    throw OptionError("tilt_max / tilt_step must be at most 12 (at most 441 tilts, each an FFT per pair)");
}

}  // namespace seqsim
