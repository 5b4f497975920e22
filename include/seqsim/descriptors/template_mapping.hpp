#pragma once
/// \file
/// The first two steps of the template framework ("A versatile framework for shape description",
/// ../shared/papers, sections 5 and 6): a feature function f on the (normalised) model surface,
/// and its mapping to the vertices of a template mesh by projection, Shepard interpolation or
/// mean-value interpolation.

#include <cstdint>
#include <string>

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

/// Feature functions f: S -> R (paper section 5). On a normalised frame the origin is the
/// centre of mass (unless centring is switched off: then it is the capture's origin).
enum class TemplateFeature {
  DistanceToCentre,  ///< |p|: the paper's experiments (9.2)
  MeanCurvature,     ///< H (Rusinkiewicz 2004, geometry/curvature.hpp), convex positive; in units of the normalised frame
  GaussianCurvature, ///< K = k1 k2 (same estimate)
  NormalX,           ///< components of the outward unit vertex normal (paper section 5), in the normalised frame
  NormalY,
  NormalZ,
  /// Local diameter (DF, geometry/shape_diameter.hpp; Gal, Shamir, Cohen-Or 2007, section IV):
  /// the `.normalized` vertex values in (0, 1], with the pose-oblivious family's default options.
  ShapeDiameter,
  /// Centricity (CF, geometry/centricity.hpp; same paper, section V): `.normalized`, in (0, 1],
  /// default options (fast mode, 128 cells).
  Centricity,
};

/// The feature function of one (normalised) mesh: values at the vertices, and at any surface
/// point (exact for the distance, linear interpolation of the vertex values otherwise).
struct FeatureFunction {
  TemplateFeature kind = TemplateFeature::DistanceToCentre;
  Eigen::VectorXd at_vertices;  ///< #V
  /// f at \p point, which lies on face \p face of \p mesh (the mesh the function was made on).
  double at(const TriangleSoup& mesh, Eigen::Index face, const Eigen::Vector3d& point) const;
};

/// f on \p mesh. ShapeDiameter and Centricity are computed on \p mesh itself (a new ray scene,
/// rays and fast-mode sources drawn as frame_shape_diameter / frame_centricity draw them for a
/// frame of seed \p seed, so a frame of that seed gets the same values); the pipeline takes a
/// frame's from the per-frame shared values instead (template_descriptors.cpp).
/// \throw NumericalError when a face index is out of range, or DF finds no enclosed volume.
FeatureFunction feature_function(const TriangleSoup& mesh, TemplateFeature kind, std::uint64_t seed = 0);

/// The seeds frame_shape_diameter and frame_centricity derive from a frame's seed.
std::uint64_t shape_diameter_seed(std::uint64_t frame_seed);
std::uint64_t centricity_seed(std::uint64_t frame_seed);

/// Mapping methods (paper section 6).
enum class TemplateMapping {
  /// 6.1, as in the ray-based descriptor of Vranic and Saupe (paper 9.1): template vertex t gets
  /// f at an intersection of the model with the ray from the origin through t; of several, the
  /// one with the largest f (the paper's rule, section 2), of equal values the farthest. For the
  /// distance to the centre that is the farthest intersection, the extent along the direction.
  /// 0 where the ray misses the model.
  Projection,
  /// 6.2: Shepard interpolation of f at area-uniform surface samples, w = |t - p|^-alpha.
  Shepard,
  /// 6.3: mean-value interpolation of f at the model's vertices (Ju, Schaefer, Warren 2005).
  MeanValue,
  /// 6.1, the other correspondence the paper names: f at the model's surface point nearest to t,
  /// searched among the faces around t's nearest model vertex (a k-d tree, nanoflann): exact
  /// unless the nearest surface point lies on a face that does not touch the nearest vertex.
  Nearest,
};

/// Projection: which of several points on one ray gives its value.
enum class ProjectionHit {
  largest,  ///< the largest feature value (the paper's rule, section 2); ties: the farthest
  farthest  ///< the farthest from the origin, whatever the feature (Vranic and Saupe's extent)
};

struct MappingOptions {
  TemplateMapping mapping = TemplateMapping::MeanValue;
  /// Projection only; the two agree for the distance to the centre.
  ProjectionHit projection_hit = ProjectionHit::largest;
  /// Shepard exponent alpha. Paper 9.2 tries 1, 2, 3; 2 is the one whose far-field behaviour
  /// matches the mean-value interpolant (the paper's reason for the range).
  double shepard_alpha = 2.0;
  /// Shepard: area-uniform samples of the model surface (the paper does not give a count).
  int shepard_samples = 10000;
  /// Shepard: seed of the samples (the run's frame seed in the pipeline, frame_seed()).
  std::uint64_t seed = 1;
};

/// f mapped to \p points (the template's vertices, in the model's normalised frame).
/// \param model the normalised model; \param feature f on it; \param points #T x 3.
/// \return #T values. \throw NumericalError when the model has no area or a ray scene fails.
Eigen::VectorXd map_feature(const TriangleSoup& model, const FeatureFunction& feature, const Vertices& points,
                            const MappingOptions& options);

/// Names used in descriptor names: "projection", "shepard", "mvc", "nearest".
std::string mapping_name(TemplateMapping mapping);

}  // namespace seqsim
