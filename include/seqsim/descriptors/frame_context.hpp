#pragma once
/// \file
/// Everything a descriptor may read about one frame, with shared intermediates computed once.

#include <cstdint>
#include <mutex>

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

/// One frame as descriptors see it. Intermediates are computed on first use, at most once,
/// so that many descriptors share one computation (thread-safe).
class FrameContext {
 public:
  /// \param reference_length the run's length unit L: centroid_ball_diameter() of the run's
  ///        first frame, so that every frame of a run is binned on the same scale. It is
  ///        invariant to rigid motion and proportional to scale, so descriptors binned in units
  ///        of L are invariant to rigid motion and to a uniform scaling of the whole run.
  /// \param seed this frame's seed, derived from the run seed and the frame index.
  FrameContext(const TriangleSoup& mesh, std::size_t frame_index, std::uint64_t seed, double reference_length);

  const TriangleSoup& mesh() const { return mesh_; }
  std::size_t frame_index() const { return frame_index_; }
  std::uint64_t seed() const { return seed_; }
  double reference_length() const { return reference_length_; }

  /// #F triangle areas.
  const Eigen::VectorXd& face_areas() const;
  double total_area() const;
  /// Centre of mass of the surface.
  const Eigen::Vector3d& surface_centroid() const;

 private:
  void compute_areas() const;

  const TriangleSoup& mesh_;
  std::size_t frame_index_;
  std::uint64_t seed_;
  double reference_length_;

  mutable std::once_flag areas_once_;
  mutable Eigen::VectorXd face_areas_;
  mutable double total_area_ = 0.0;
  mutable Eigen::Vector3d centroid_ = Eigen::Vector3d::Zero();
};

}  // namespace seqsim
