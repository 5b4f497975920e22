#pragma once
/// \file
/// The local diameter (shape diameter) function: for each surface point, a robust mean of the
/// lengths of rays cast in a cone around the inward normal to the opposite side of the volume.
///
/// Gal, Shamir, Cohen-Or, "Pose-oblivious shape signature", IEEE TVCG 13(2), 2007, section IV.

#include <cstdint>
#include <vector>

#include "seqsim/geometry/ray_scene.hpp"
#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

struct ShapeDiameterOptions {
  /// Full opening angle of the cone in degrees. Section IV: "a large opening angle of 120
  /// degrees" (the OCR of our copy reads "22f"; 120 is the published value, also CGAL's default
  /// of 2/3 pi).
  double cone_angle = 120.0;
  /// Rays per cone; section IV: "we sample 50 rays for each cone".
  int rays = 50;
  /// Fraction of the shortest accepted ray lengths discarded; section IV: "bottom 10%".
  double trim_low = 0.1;
  /// Fraction of the longest accepted ray lengths discarded; section IV: "top 30%".
  double trim_high = 0.3;
  /// Passes of averaging each vertex value with its one-ring neighbours; section IV: "we further
  /// smooth the function values on the mesh by averaging the value of each vertex with its
  /// neighbors" (one pass).
  int smoothing_passes = 1;
  /// The values are divided by this area-weighted quantile of the smoothed diameters and clamped
  /// to 1 (the share 1 - q of the surface above it). Not in the paper, which divides by the
  /// largest value (1 here): that is one vertex's, and moves with the noise of a few rays, with
  /// holes and with the fans that close them, and every value of the frame moves with it
  /// (docs/descriptors-pose-oblivious.md, "Normalising DF").
  double normalization_quantile = 0.99;
  /// Not in the paper: the frame's ray scene. 0: a new BVH (SAH) for every frame. 1: a pooled scene
  /// of the same topology gets the frame's vertices and its BVH refitted (about 20x cheaper than a
  /// build), but a BVH refitted far from the pose it was built for casts rays more slowly; the
  /// build is about 2% of a frame's DF, so refitting lost more than it saved on the captured
  /// sequences (docs/descriptors-pose-oblivious.md, "Measured"). Results agree up to exact ties.
  bool refit = false;
};

/// \throw OptionError naming \p prefix (e.g. "df.") and the bad field.
void validate(const ShapeDiameterOptions& options, const char* prefix);

/// Directions of the cone's rays in a frame whose z axis is the cone axis: uniform over the solid
/// angle of the cap (cos theta stratified, k + 1/2 of n steps in [cos(angle/2), 1]) and spread in
/// azimuth by the golden angle (a Vogel spiral on the cap), so that every cone sees the same
/// distribution of polar angles. Rotated per point by \p azimuth about z.
std::vector<Eigen::Vector3d> cone_directions(const ShapeDiameterOptions& options, double azimuth = 0.0);

/// The robust mean of section IV over \p lengths (modified): sorted, the bottom trim_low and top
/// trim_high fractions (floor of fraction x count) dropped, the rest averaged; at least one value
/// is kept. \pre lengths not empty.
double trimmed_mean(std::vector<double>& lengths, double trim_low, double trim_high);

/// Ray statistics of one evaluation.
struct RayCounts {
  std::int64_t cast = 0;
  std::int64_t missed = 0;    ///< no hit at all: a hole, or a ray leaving an open surface
  std::int64_t rejected = 0;  ///< the closest hit faced the ray (entered the volume): discarded
  std::int64_t points_without_value = 0;  ///< points whose every ray missed or was rejected
};

/// Raw diameters at arbitrary surface points: for point i, a cone around -normals.row(i) with its
/// apex at points.row(i). A hit is accepted when the hit triangle's outward normal points along
/// the ray (the ray leaves the volume there; the same acute-angle test as CGAL's sdf_values);
/// misses and rejected hits are ignored. Points without any accepted ray get NaN.
/// \param normals unit outward normals (#P x 3); a zero row casts no ray (NaN).
/// \param seed the azimuth of point i's cone derives from (seed, i), see cone_directions().
Eigen::VectorXd shape_diameter_at_points(const RayScene& scene, const TriangleSoup& mesh, const Vertices& points,
                                         const Vertices& normals, const ShapeDiameterOptions& options,
                                         std::uint64_t seed, RayCounts* counts = nullptr);

/// The value below which the share \p q of the surface lies: each vertex weighted by the area of
/// its faces, values ascending (ties by index). Vertices in no face do not count; 0 if none.
double area_weighted_quantile(const TriangleSoup& mesh, const Eigen::VectorXd& values, double q);

/// The local diameter function of every vertex (section IV).
struct ShapeDiameterValues {
  /// #V robust mean ray length at each vertex, in mesh units; gaps (no accepted ray) filled from
  /// neighbours, before smoothing.
  Eigen::VectorXd raw;
  /// #V after smoothing_passes of one-ring averaging, in mesh units.
  Eigen::VectorXd smoothed;
  /// #V smoothed / (its normalization_quantile), clamped to [0, 1]: the DF of the paper (scale
  /// invariant) when that is the maximum.
  Eigen::VectorXd normalized;
  RayCounts counts;
};

/// The DF of \p mesh. Vertex normals are area-weighted face normals, flipped for a mesh whose
/// signed volume is negative (inward-facing triangles). Vertices without an accepted ray take
/// the mean of their neighbours' values (repeatedly, inward from the gap's border); a component
/// where no ray hit takes the mean of all values. Vertices in no face get 0.
/// \throw NumericalError when no ray of the whole mesh was accepted (no enclosed volume).
ShapeDiameterValues shape_diameter(const TriangleSoup& mesh, const RayScene& scene,
                                   const ShapeDiameterOptions& options, std::uint64_t seed);

/// The smoothed values over their maximum: the paper's DF, whatever normalization_quantile the
/// values were made with (the template descriptors' feature keeps it).
inline Eigen::VectorXd by_largest(const ShapeDiameterValues& values) { return values.smoothed / values.smoothed.maxCoeff(); }

/// #V area-weighted unit vertex normals (zero for a vertex in no face or with zero area).
Vertices vertex_normals(const TriangleSoup& mesh);

/// Each vertex's one-ring neighbours (from the faces), sorted, without duplicates.
std::vector<std::vector<int>> vertex_neighbours(const TriangleSoup& mesh);

}  // namespace seqsim
