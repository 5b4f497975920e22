#include "seqsim/geometry/mean_value_coordinates.hpp"

#include <Eigen/Geometry>
#include <tbb/parallel_for.h>

#include <cmath>
#include <string>
#include <vector>

#include "seqsim/core/error.hpp"

namespace seqsim {
namespace {

/// One point: Ju, Schaefer, Warren 2005, figure 4. \p u and \p d are scratch of size #V.
Eigen::RowVectorXd interpolate_at(const TriangleSoup& mesh, const Eigen::MatrixXd& values, const Eigen::Vector3d& x,
                                  double epsilon, std::vector<Eigen::Vector3d>& u, std::vector<double>& d) {
  const Eigen::Index n = mesh.V.rows();
  double scale = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::Vector3d e = mesh.V.row(j).transpose() - x;
    d[j] = e.norm();
    scale = std::max(scale, d[j]);
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    if (d[j] <= epsilon * scale) {  // at a vertex: its value (Lagrange property)
      return values.row(j);
    }
    u[j] = (mesh.V.row(j).transpose() - x) / d[j];
  }
  const int k = static_cast<int>(values.cols());
  Eigen::RowVectorXd total = Eigen::RowVectorXd::Zero(k);
  double total_weight = 0.0;
  constexpr double pi = 3.14159265358979323846;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const int p[3] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    double theta[3], l[3];
    for (int i = 0; i < 3; ++i) {
      l[i] = (u[p[(i + 1) % 3]] - u[p[(i + 2) % 3]]).norm();
      theta[i] = 2.0 * std::asin(std::min(1.0, 0.5 * l[i]));
    }
    const double h = 0.5 * (theta[0] + theta[1] + theta[2]);
    if (pi - h < epsilon) {  // x on the triangle: 2D barycentric coordinates
      double w[3], sum = 0.0;
      for (int i = 0; i < 3; ++i) {
        w[i] = std::sin(theta[i]) * d[p[(i + 2) % 3]] * d[p[(i + 1) % 3]];
        sum += w[i];
      }
      return (w[0] * values.row(p[0]) + w[1] * values.row(p[1]) + w[2] * values.row(p[2])) / sum;
    }
    const double det = u[p[0]].dot(u[p[1]].cross(u[p[2]]));
    const double sign = det < 0.0 ? -1.0 : 1.0;
    // theta = 2 asin(l / 2), so sin theta = l sqrt(1 - l^2 / 4) and cos theta = 1 - l^2 / 2:
    // one sin/cos pair per triangle instead of four sines.
    double c[3], s[3], sin_theta[3], cos_theta[3];
    bool coplanar = false;
    for (int i = 0; i < 3; ++i) {
      const double half = std::min(1.0, 0.5 * l[i]);
      sin_theta[i] = 2.0 * half * std::sqrt(1.0 - half * half);
      cos_theta[i] = 1.0 - 2.0 * half * half;
    }
    const double sin_h = std::sin(h), cos_h = std::cos(h);
    for (int i = 0; i < 3; ++i) {
      const double denominator = sin_theta[(i + 1) % 3] * sin_theta[(i + 2) % 3];
      const double sin_h_minus_theta = sin_h * cos_theta[i] - cos_h * sin_theta[i];
      c[i] = denominator > 0.0 ? 2.0 * sin_h * sin_h_minus_theta / denominator - 1.0 : 1.0;
      s[i] = sign * std::sqrt(std::max(0.0, 1.0 - c[i] * c[i]));
      if (std::abs(s[i]) <= epsilon) coplanar = true;
    }
    if (coplanar) continue;  // x outside the triangle, in its plane: no contribution
    for (int i = 0; i < 3; ++i) {
      const int next = (i + 1) % 3, previous = (i + 2) % 3;
      const double w = (theta[i] - c[next] * theta[previous] - c[previous] * theta[next]) /
                       (d[p[i]] * sin_theta[next] * s[previous]);
      total += w * values.row(p[i]);
      total_weight += w;
    }
  }
  if (!(std::abs(total_weight) > 0.0) || !std::isfinite(total_weight))
    throw NumericalError("mean-value interpolation: zero total weight at a point (empty or degenerate mesh)");
  return total / total_weight;
}

}  // namespace

Eigen::MatrixXd mean_value_interpolate(const TriangleSoup& mesh, const Eigen::MatrixXd& values, const Vertices& points,
                                       const MeanValueOptions& options) {
  if (values.rows() != mesh.V.rows())
    throw NumericalError("mean-value interpolation: " + std::to_string(values.rows()) + " values for " +
                         std::to_string(mesh.V.rows()) + " vertices");
  if (mesh.F.rows() == 0) throw NumericalError("mean-value interpolation: the mesh has no faces");
  Eigen::MatrixXd out(points.rows(), values.cols());
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, points.rows(), 8), [&](const tbb::blocked_range<Eigen::Index>& r) {
    std::vector<Eigen::Vector3d> u(static_cast<std::size_t>(mesh.V.rows()));
    std::vector<double> d(static_cast<std::size_t>(mesh.V.rows()));
    for (Eigen::Index q = r.begin(); q != r.end(); ++q)
      out.row(q) = interpolate_at(mesh, values, points.row(q).transpose(), options.epsilon, u, d);
  });
  return out;
}

}  // namespace seqsim
