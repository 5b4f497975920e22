#include "seqsim/evaluation/rigid_registration.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <string>

#include "seqsim/core/error.hpp"

namespace seqsim {

Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& cross_covariance) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cross_covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d& U = svd.matrixU();
  const Eigen::Matrix3d& V = svd.matrixV();
  // Umeyama (1991), eq. 39-40: flip the axis of the smallest singular value when V U^T is a
  // reflection, which gives the best proper rotation.
  Eigen::Vector3d signs(1.0, 1.0, (V * U.transpose()).determinant() < 0.0 ? -1.0 : 1.0);
  return V * signs.asDiagonal() * U.transpose();
}

RigidTransform kabsch(const Vertices& source, const Vertices& target) {
  if (source.rows() == 0 || source.rows() != target.rows())
    throw NumericalError("rigid registration needs two non-empty point sets of equal size, got " +
                         std::to_string(source.rows()) + " and " + std::to_string(target.rows()) + " points");
  const Eigen::RowVector3d source_mean = source.colwise().mean();
  const Eigen::RowVector3d target_mean = target.colwise().mean();
  const Eigen::Matrix3d H = (source.rowwise() - source_mean).transpose() * (target.rowwise() - target_mean);
  RigidTransform transform;
  transform.rotation = nearest_rotation(H);
  transform.translation = target_mean.transpose() - transform.rotation * source_mean.transpose();
  return transform;
}

}  // namespace seqsim
