#include "seqsim/descriptors/template_mapping.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/geometry/centricity.hpp"
#include "seqsim/geometry/curvature.hpp"
#include "seqsim/geometry/mean_value_coordinates.hpp"
#include "seqsim/geometry/ray_scene.hpp"
#include "seqsim/geometry/shape_diameter.hpp"
#include "seqsim/geometry/shepard_interpolation.hpp"

#include "geometry/vertex_kdtree.hpp"

namespace seqsim {
namespace {

/// Barycentric coordinates of \p p (projected to the plane of the face) in face \p f.
Eigen::Vector3d barycentric(const TriangleSoup& mesh, Eigen::Index f, const Eigen::Vector3d& p) {
  const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)).transpose();
  const Eigen::Vector3d b = mesh.V.row(mesh.F(f, 1)).transpose();
  const Eigen::Vector3d c = mesh.V.row(mesh.F(f, 2)).transpose();
  const Eigen::Vector3d e1 = b - a, e2 = c - a, q = p - a;
  const double d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2);
  const double det = d11 * d22 - d12 * d12;
  if (!(det > 0.0)) return Eigen::Vector3d(1.0 / 3, 1.0 / 3, 1.0 / 3);
  const double v = (d22 * q.dot(e1) - d12 * q.dot(e2)) / det;
  const double w = (d11 * q.dot(e2) - d12 * q.dot(e1)) / det;
  return Eigen::Vector3d(1.0 - v - w, v, w);
}

/// Projection (paper 6.1): template vertex t gets f at a point where the ray from the origin
/// through t meets the model. Where it meets it several times, the one with the largest f: the
/// paper's rule (section 2, for the ray-based descriptor the framework generalises: "one resolves
/// the ambiguity by selecting the larger function value"); of equal values, the farthest. For the
/// distance to the centre the farthest hit has the largest value (Vranic and Saupe's extent), so
/// that feature casts one ray per vertex; the others follow each ray through all its hits.
Eigen::VectorXd project_by_rays(const TriangleSoup& model, const FeatureFunction& feature, const Vertices& points,
                                ProjectionHit rule) {
  // Rays come back from outside: origin R d, direction -d, stopped at the origin (t_far = R), so
  // the first hit is the farthest from the origin and later ones come nearer.
  const double radius = 1.01 * model.V.rowwise().norm().maxCoeff() + 1e-6;
  const std::shared_ptr<const RayScene> scene = RayScenePool::frames().acquire(model);
  std::vector<Ray> rays(static_cast<std::size_t>(points.rows()));
  std::vector<Eigen::Vector3d> directions(rays.size());
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const double norm = points.row(i).norm();
    const Eigen::Vector3d d = norm > 0.0 ? Eigen::Vector3d(points.row(i).transpose() / norm) : Eigen::Vector3d::UnitX();
    directions[static_cast<std::size_t>(i)] = d;
    Ray& ray = rays[static_cast<std::size_t>(i)];
    for (int k = 0; k < 3; ++k) {
      ray.origin[k] = static_cast<float>(radius * d[k]);
      ray.direction[k] = static_cast<float>(-d[k]);
    }
    ray.t_near = 0.0f;
    ray.t_far = static_cast<float>(radius);
  }
  std::vector<RayHit> hits(rays.size());
  scene->intersect(rays.data(), hits.data(), rays.size());
  Eigen::VectorXd out(points.rows());
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const RayHit& hit = hits[static_cast<std::size_t>(i)];
    if (hit.face < 0) {
      out[i] = 0.0;  // Vranic and Saupe: a direction without intersection has extent 0
      continue;
    }
    const double r = radius - static_cast<double>(hit.distance);
    out[i] = feature.kind == TemplateFeature::DistanceToCentre
                 ? std::max(0.0, r)
                 : feature.at(model, hit.face, r * directions[static_cast<std::size_t>(i)]);
  }
  if (feature.kind == TemplateFeature::DistanceToCentre || rule == ProjectionHit::farthest) return out;

  // The nearer hits: each ray is cast again from just past its last hit until it finds none.
  // Surfaces closer together along a ray than `step` count as one (the first of them).
  const float step = static_cast<float>(1e-5 * radius);
  std::vector<std::size_t> open;  // rays whose last cast hit, as indices into rays
  for (std::size_t i = 0; i < rays.size(); ++i)
    if (hits[i].face >= 0) open.push_back(i);
  std::vector<Ray> again;
  std::vector<RayHit> found;
  while (!open.empty()) {
    again.clear();
    for (const std::size_t i : open) {
      Ray ray = rays[i];
      ray.t_near = hits[i].distance + step;
      again.push_back(ray);
    }
    found.assign(again.size(), RayHit{});
    scene->intersect(again.data(), found.data(), again.size());
    std::vector<std::size_t> still_open;
    for (std::size_t k = 0; k < open.size(); ++k) {
      const std::size_t i = open[k];
      if (found[k].face < 0 || !(found[k].distance > hits[i].distance)) continue;
      hits[i] = found[k];
      const double r = radius - static_cast<double>(found[k].distance);
      const double value = feature.at(model, found[k].face, r * directions[i]);
      const auto row = static_cast<Eigen::Index>(i);
      if (value > out[row]) out[row] = value;  // strictly larger: a tie keeps the farther hit
      still_open.push_back(i);
    }
    open.swap(still_open);
  }
  return out;
}

Eigen::VectorXd shepard(const TriangleSoup& model, const FeatureFunction& feature, const Vertices& points,
                        const MappingOptions& options) {
  // Area-uniform samples (Osada et al. 2002, 4.1), face chosen by the cumulative area.
  std::vector<double> cumulative(static_cast<std::size_t>(model.F.rows()));
  double total = 0.0;
  for (Eigen::Index f = 0; f < model.F.rows(); ++f) {
    const Eigen::Vector3d a = model.V.row(model.F(f, 0)).transpose();
    total += 0.5 * (model.V.row(model.F(f, 1)).transpose() - a).cross(model.V.row(model.F(f, 2)).transpose() - a).norm();
    cumulative[static_cast<std::size_t>(f)] = total;
  }
  if (!(total > 0.0)) throw NumericalError("template mapping: the model has zero area");
  Rng rng(options.seed);
  const int n = options.shepard_samples;
  Vertices samples(n, 3);
  Eigen::MatrixXd values(n, 1);
  for (int i = 0; i < n; ++i) {
    const double pick = rng.uniform() * total;
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), pick);
    const Eigen::Index f = std::min<Eigen::Index>(it - cumulative.begin(), model.F.rows() - 1);
    const double r1 = std::sqrt(rng.uniform()), r2 = rng.uniform();
    const Eigen::Vector3d p = (1.0 - r1) * model.V.row(model.F(f, 0)).transpose() +
                              r1 * (1.0 - r2) * model.V.row(model.F(f, 1)).transpose() +
                              r1 * r2 * model.V.row(model.F(f, 2)).transpose();
    samples.row(i) = p.transpose();
    values(i, 0) = feature.at(model, f, p);
  }
  return shepard_interpolate(samples, values, points, options.shepard_alpha).col(0);
}

/// The closest point to \p p of triangle abc (Ericson, "Real-time collision detection", 5.1.5).
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denominator = va + vb + vc;
  if (!(denominator > 0.0)) return a;  // a degenerate triangle
  return a + ab * (vb / denominator) + ac * (vc / denominator);
}

Eigen::VectorXd nearest_point(const TriangleSoup& model, const FeatureFunction& feature, const Vertices& points) {
  const VerticesAdaptor adaptor{&model.V};
  VertexTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  // Faces around each vertex (CSR).
  const Eigen::Index n = model.V.rows();
  std::vector<int> start(static_cast<std::size_t>(n) + 1, 0), faces(static_cast<std::size_t>(3 * model.F.rows()));
  for (Eigen::Index f = 0; f < model.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++start[static_cast<std::size_t>(model.F(f, k)) + 1];
  for (Eigen::Index i = 0; i < n; ++i) start[static_cast<std::size_t>(i) + 1] += start[static_cast<std::size_t>(i)];
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (Eigen::Index f = 0; f < model.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) faces[static_cast<std::size_t>(fill[static_cast<std::size_t>(model.F(f, k))]++)] = static_cast<int>(f);
  Eigen::VectorXd out(points.rows());
  for (Eigen::Index q = 0; q < points.rows(); ++q) {
    const Eigen::Vector3d p = points.row(q).transpose();
    std::size_t nearest = 0;
    double squared = 0.0;
    nanoflann::KNNResultSet<double, std::size_t> result(1);
    result.init(&nearest, &squared);
    tree.findNeighbors(result, p.data(), nanoflann::SearchParams());
    double best = std::numeric_limits<double>::infinity();
    Eigen::Index best_face = -1;
    Eigen::Vector3d best_point = model.V.row(static_cast<Eigen::Index>(nearest)).transpose();
    for (int k = start[nearest]; k < start[nearest + 1]; ++k) {
      const Eigen::Index f = faces[static_cast<std::size_t>(k)];
      const Eigen::Vector3d x = closest_point_on_triangle(p, model.V.row(model.F(f, 0)).transpose(),
                                                         model.V.row(model.F(f, 1)).transpose(),
                                                         model.V.row(model.F(f, 2)).transpose());
      const double d = (x - p).squaredNorm();
      if (d < best) best = d, best_face = f, best_point = x;
    }
    out[q] = best_face >= 0 ? feature.at(model, best_face, best_point)
                            : (feature.kind == TemplateFeature::DistanceToCentre ? best_point.norm() : 0.0);
  }
  return out;
}

}  // namespace

double FeatureFunction::at(const TriangleSoup& mesh, Eigen::Index face, const Eigen::Vector3d& point) const {
  if (kind == TemplateFeature::DistanceToCentre) return point.norm();
  const Eigen::Vector3d w = barycentric(mesh, face, point);
  return w[0] * at_vertices[mesh.F(face, 0)] + w[1] * at_vertices[mesh.F(face, 1)] + w[2] * at_vertices[mesh.F(face, 2)];
}

std::uint64_t shape_diameter_seed(std::uint64_t frame_seed) {
  return derive_seed(frame_seed, 0, hash_name("shape-diameter"));  // as frame_shape_diameter
}

std::uint64_t centricity_seed(std::uint64_t frame_seed) {
  return derive_seed(frame_seed, 0, hash_name("centricity"));  // as frame_centricity
}

FeatureFunction feature_function(const TriangleSoup& mesh, TemplateFeature kind, std::uint64_t seed) {
  FeatureFunction f;
  f.kind = kind;
  if (kind == TemplateFeature::DistanceToCentre) {
    f.at_vertices = mesh.V.rowwise().norm();
    return f;
  }
  if (kind == TemplateFeature::ShapeDiameter) {
    const RayScene scene(mesh, false);
    f.at_vertices = by_largest(shape_diameter(mesh, scene, ShapeDiameterOptions{}, shape_diameter_seed(seed)));
    return f;
  }
  if (kind == TemplateFeature::Centricity) {
    f.at_vertices = centricity(mesh, CentricityOptions{}, centricity_seed(seed)).normalized;
    return f;
  }
  const PrincipalCurvatures curvatures = principal_curvatures(mesh);
  switch (kind) {
    case TemplateFeature::MeanCurvature: f.at_vertices = curvatures.mean; break;
    case TemplateFeature::GaussianCurvature: f.at_vertices = curvatures.k1.cwiseProduct(curvatures.k2); break;
    case TemplateFeature::NormalX: f.at_vertices = curvatures.normals.col(0); break;
    case TemplateFeature::NormalY: f.at_vertices = curvatures.normals.col(1); break;
    case TemplateFeature::NormalZ: f.at_vertices = curvatures.normals.col(2); break;
    case TemplateFeature::DistanceToCentre:
    case TemplateFeature::ShapeDiameter:
    case TemplateFeature::Centricity: break;
  }
  return f;
}

Eigen::VectorXd map_feature(const TriangleSoup& model, const FeatureFunction& feature, const Vertices& points,
                            const MappingOptions& options) {
  if (model.F.rows() == 0) throw NumericalError("template mapping: the model has no faces");
  switch (options.mapping) {
    case TemplateMapping::Projection: return project_by_rays(model, feature, points, options.projection_hit);
    case TemplateMapping::Shepard: return shepard(model, feature, points, options);
    case TemplateMapping::MeanValue: return mean_value_interpolate(model, feature.at_vertices, points).col(0);
    case TemplateMapping::Nearest: return nearest_point(model, feature, points);
  }
  throw NumericalError("template mapping: unknown method");
}

std::string mapping_name(TemplateMapping mapping) {
  switch (mapping) {
    case TemplateMapping::Projection: return "projection";
    case TemplateMapping::Shepard: return "shepard";
    case TemplateMapping::MeanValue: return "mvc";
    case TemplateMapping::Nearest: return "nearest";
  }
  return "";
}

}  // namespace seqsim
