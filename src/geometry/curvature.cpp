#include "seqsim/geometry/curvature.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "seqsim/core/error.hpp"

namespace seqsim {
namespace {

using Vec3 = Eigen::Vector3d;

/// Rotates the frame (u, v) rigidly so that its normal u x v becomes \p new_normal
/// (Rusinkiewicz 2004, section 3: the tensor is carried between tangent planes this way).
void rotate_frame(const Vec3& u, const Vec3& v, const Vec3& new_normal, Vec3& new_u, Vec3& new_v) {
  new_u = u;
  new_v = v;
  const Vec3 old_normal = u.cross(v);
  const double ndot = old_normal.dot(new_normal);
  if (ndot <= -1.0) {
    new_u = -new_u;
    new_v = -new_v;
    return;
  }
  const Vec3 perp_old = new_normal - ndot * old_normal;
  const Vec3 dperp = (old_normal + new_normal) / (1.0 + ndot);
  new_u -= dperp * new_u.dot(perp_old);
  new_v -= dperp * new_v.dot(perp_old);
}

/// The tensor (ku, kuv, kv) given in the frame (old_u, old_v), re-expressed in (new_u, new_v).
void project_tensor(const Vec3& old_u, const Vec3& old_v, double ku, double kuv, double kv, const Vec3& new_u,
                    const Vec3& new_v, double& out_ku, double& out_kuv, double& out_kv) {
  Vec3 r_new_u, r_new_v;
  rotate_frame(new_u, new_v, old_u.cross(old_v), r_new_u, r_new_v);
  const double u1 = r_new_u.dot(old_u), v1 = r_new_u.dot(old_v);
  const double u2 = r_new_v.dot(old_u), v2 = r_new_v.dot(old_v);
  out_ku = ku * u1 * u1 + kuv * (2.0 * u1 * v1) + kv * v1 * v1;
  out_kuv = ku * u1 * u2 + kuv * (u1 * v2 + u2 * v1) + kv * v1 * v2;
  out_kv = ku * u2 * u2 + kuv * (2.0 * u2 * v2) + kv * v2 * v2;
}

/// A unit vector perpendicular to the unit vector \p n.
Vec3 any_perpendicular(const Vec3& n) {
  const Vec3 axis = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return n.cross(axis).normalized();
}

}  // namespace

PrincipalCurvatures principal_curvatures(const TriangleSoup& mesh, const CurvatureOptions& options) {
  const Eigen::Index n = mesh.V.rows(), m = mesh.F.rows();
  for (Eigen::Index f = 0; f < m; ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.F(f, k) < 0 || mesh.F(f, k) >= n)
        throw NumericalError("curvature: face " + std::to_string(f) + " refers to vertex " +
                             std::to_string(mesh.F(f, k)) + " of " + std::to_string(n));
  PrincipalCurvatures out;
  // Only a closed surface has an inside: an open one (a cartoon character with holes) can have a
  // negative signed volume in some frames and not in others, and flipping those frames alone
  // would flip the sign of their curvature against the rest of the capture.
  out.flipped = options.orient_outward && signed_volume(mesh) < 0.0 && count_boundary_edges(mesh.F) == 0;
  // Flipping the winding of every face flips face and vertex normals together.
  const auto corner = [&](Eigen::Index f, int k) { return mesh.F(f, out.flipped ? (3 - k) % 3 : k); };

  // Vertex normals with Max's weights (1999), as Rusinkiewicz uses; Voronoi corner areas.
  Vertices normals = Vertices::Zero(n, 3);
  Eigen::MatrixX3d corner_area = Eigen::MatrixX3d::Zero(m, 3);
  Eigen::VectorXd point_area = Eigen::VectorXd::Zero(n);
  Eigen::Matrix<bool, Eigen::Dynamic, 1> face_used = Eigen::Matrix<bool, Eigen::Dynamic, 1>::Constant(m, false);
  for (Eigen::Index f = 0; f < m; ++f) {
    const int c[3] = {corner(f, 0), corner(f, 1), corner(f, 2)};
    const Vec3 p[3] = {mesh.V.row(c[0]).transpose(), mesh.V.row(c[1]).transpose(), mesh.V.row(c[2]).transpose()};
    const Vec3 e[3] = {p[2] - p[1], p[0] - p[2], p[1] - p[0]};
    const double l2[3] = {e[0].squaredNorm(), e[1].squaredNorm(), e[2].squaredNorm()};
    const Vec3 face_normal = e[0].cross(e[1]);
    const double area = 0.5 * face_normal.norm();
    if (!(area > 0.0) || !std::isfinite(area)) continue;
    face_used[f] = true;
    // Corner k lies between the edges opposite k+1 and k+2.
    for (int k = 0; k < 3; ++k) normals.row(c[k]) += face_normal.transpose() / (l2[(k + 1) % 3] * l2[(k + 2) % 3]);
    const double dot[3] = {-e[1].dot(e[2]), -e[2].dot(e[0]), -e[0].dot(e[1])};
    const int obtuse = dot[0] < 0.0 ? 0 : dot[1] < 0.0 ? 1 : dot[2] < 0.0 ? 2 : -1;
    for (int k = 0; k < 3; ++k) {
      const int a = (k + 1) % 3, b = (k + 2) % 3;
      corner_area(f, k) = obtuse >= 0 ? (k == obtuse ? 0.5 : 0.25) * area
                                      : (l2[a] * dot[a] + l2[b] * dot[b]) / (16.0 * area);
      point_area[c[k]] += corner_area(f, k);
    }
  }
  Eigen::Matrix<bool, Eigen::Dynamic, 1> has_face = Eigen::Matrix<bool, Eigen::Dynamic, 1>::Constant(n, false);
  for (Eigen::Index v = 0; v < n; ++v) {
    const double length = normals.row(v).norm();
    if (length > 0.0 && point_area[v] > 0.0) {
      normals.row(v) /= length;
      has_face[v] = true;
    } else {
      normals.row(v).setZero();
      ++out.vertices_without_faces;
    }
  }

  // An initial tangent frame per vertex.
  Vertices frame_u = Vertices::Zero(n, 3), frame_v = Vertices::Zero(n, 3);
  for (Eigen::Index f = 0; f < m; ++f) {
    if (!face_used[f]) continue;
    for (int k = 0; k < 3; ++k) {
      const int v = corner(f, k), w = corner(f, (k + 1) % 3);
      frame_u.row(v) = mesh.V.row(w) - mesh.V.row(v);
    }
  }
  for (Eigen::Index v = 0; v < n; ++v) {
    if (!has_face[v]) continue;
    const Vec3 normal = normals.row(v).transpose();
    Vec3 u = Vec3(frame_u.row(v).transpose()).cross(normal);
    u = u.norm() > 0.0 ? u.normalized() : any_perpendicular(normal);
    frame_u.row(v) = u.transpose();
    frame_v.row(v) = normal.cross(u).transpose();
  }

  // Per-face second fundamental form, accumulated into the vertex frames.
  Eigen::VectorXd t_uu = Eigen::VectorXd::Zero(n), t_uv = Eigen::VectorXd::Zero(n), t_vv = Eigen::VectorXd::Zero(n);
  for (Eigen::Index f = 0; f < m; ++f) {
    if (!face_used[f]) {
      ++out.skipped_faces;
      continue;
    }
    const int c[3] = {corner(f, 0), corner(f, 1), corner(f, 2)};
    const Vec3 p[3] = {mesh.V.row(c[0]).transpose(), mesh.V.row(c[1]).transpose(), mesh.V.row(c[2]).transpose()};
    const Vec3 e[3] = {p[2] - p[1], p[0] - p[2], p[1] - p[0]};
    const Vec3 t = e[0].normalized();
    const Vec3 face_normal = e[0].cross(e[1]).normalized();
    const Vec3 b = face_normal.cross(t).normalized();
    // Least squares for II = [ku kuv; kuv kv]: II (e.t, e.b) = (dn.t, dn.b) along each edge, with
    // dn the difference of the vertex normals at its ends (Rusinkiewicz 2004, eq. 5).
    Eigen::Matrix3d w = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const double u = e[k].dot(t), v = e[k].dot(b);
      w(0, 0) += u * u;
      w(0, 1) += u * v;
      w(2, 2) += v * v;
      // e[k] runs from corner k+1 to corner k+2, so dn does too.
      const Vec3 dn = normals.row(c[(k + 2) % 3]).transpose() - normals.row(c[(k + 1) % 3]).transpose();
      const double dnu = dn.dot(t), dnv = dn.dot(b);
      rhs[0] += dnu * u;
      rhs[1] += dnu * v + dnv * u;
      rhs[2] += dnv * v;
    }
    w(1, 1) = w(0, 0) + w(2, 2);
    w(1, 2) = w(0, 1);
    w(1, 0) = w(0, 1);
    w(2, 1) = w(1, 2);
    const Eigen::LDLT<Eigen::Matrix3d> solver(w);
    if (solver.info() != Eigen::Success || !(std::abs(solver.vectorD().minCoeff()) > 1e-300 * w.norm())) {
      ++out.skipped_faces;
      continue;
    }
    const Eigen::Vector3d form = solver.solve(rhs);
    if (!form.allFinite()) {
      ++out.skipped_faces;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const int v = c[k];
      double uu, uv, vv;
      project_tensor(t, b, form[0], form[1], form[2], frame_u.row(v).transpose(), frame_v.row(v).transpose(), uu, uv, vv);
      const double weight = corner_area(f, k) / point_area[v];
      t_uu[v] += weight * uu;
      t_uv[v] += weight * uv;
      t_vv[v] += weight * vv;
    }
  }

  out.k1 = Eigen::VectorXd::Zero(n);
  out.k2 = Eigen::VectorXd::Zero(n);
  out.direction1 = Vertices::Zero(n, 3);
  out.direction2 = Vertices::Zero(n, 3);
  for (Eigen::Index v = 0; v < n; ++v) {
    if (!has_face[v]) continue;
    Eigen::Matrix2d tensor;
    tensor << t_uu[v], t_uv[v], t_uv[v], t_vv[v];
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(tensor);
    out.k2[v] = eig.eigenvalues()[0];
    out.k1[v] = eig.eigenvalues()[1];
    out.direction1.row(v) = eig.eigenvectors()(0, 1) * frame_u.row(v) + eig.eigenvectors()(1, 1) * frame_v.row(v);
    out.direction2.row(v) = eig.eigenvectors()(0, 0) * frame_u.row(v) + eig.eigenvectors()(1, 0) * frame_v.row(v);
  }
  out.mean = 0.5 * (out.k1 + out.k2);
  out.normals = std::move(normals);
  return out;
}

}  // namespace seqsim
