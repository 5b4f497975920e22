#include "seqsim/geometry/triangle_soup.hpp"

#include <algorithm>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

namespace seqsim {

Eigen::VectorXd face_areas(const TriangleSoup& mesh) {
  Eigen::VectorXd areas(mesh.F.rows());
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0));
    const Eigen::Vector3d b = mesh.V.row(mesh.F(f, 1));
    const Eigen::Vector3d c = mesh.V.row(mesh.F(f, 2));
    areas[f] = 0.5 * (b - a).cross(c - a).norm();
  }
  return areas;
}

Eigen::Vector3d surface_centroid(const TriangleSoup& mesh, const Eigen::VectorXd& areas) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d centre =
        (mesh.V.row(mesh.F(f, 0)) + mesh.V.row(mesh.F(f, 1)) + mesh.V.row(mesh.F(f, 2))) / 3.0;
    sum += areas[f] * centre;
  }
  return sum / areas.sum();
}

Eigen::Vector3d bounding_box_extent(const TriangleSoup& mesh) {
  if (mesh.V.rows() == 0) return Eigen::Vector3d::Zero();
  return (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).transpose();
}

double centroid_ball_diameter(const TriangleSoup& mesh) {
  const Eigen::Vector3d centre = surface_centroid(mesh, face_areas(mesh));
  return 2.0 * (mesh.V.rowwise() - centre.transpose()).rowwise().norm().maxCoeff();
}

TriangleSoup transformed(const TriangleSoup& mesh, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                         double scale) {
  TriangleSoup out{mesh.V, mesh.F};
  for (Eigen::Index i = 0; i < out.V.rows(); ++i) {
    const Eigen::Vector3d p = mesh.V.row(i);
    out.V.row(i) = (scale * (R * p) + t).transpose();
  }
  return out;
}

std::size_t count_boundary_edges(const Faces& F) {
  std::vector<std::pair<int, int>> edges;
  edges.reserve(static_cast<std::size_t>(F.rows()) * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  std::size_t boundary = 0;
  for (std::size_t k = 0; k < edges.size();) {
    std::size_t end = k + 1;
    while (end < edges.size() && edges[end] == edges[k]) ++end;
    boundary += end - k == 1 ? 1 : 0;
    k = end;
  }
  return boundary;
}

}  // namespace seqsim
