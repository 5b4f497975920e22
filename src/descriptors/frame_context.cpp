#include "seqsim/descriptors/frame_context.hpp"

namespace seqsim {

FrameContext::FrameContext(const TriangleSoup& mesh, std::size_t frame_index, std::uint64_t seed,
                           double reference_length)
    : mesh_(mesh), frame_index_(frame_index), seed_(seed), reference_length_(reference_length) {}

void FrameContext::compute_areas() const {
  std::call_once(areas_once_, [this] {
    face_areas_ = seqsim::face_areas(mesh_);
    total_area_ = face_areas_.sum();
    if (total_area_ > 0.0) centroid_ = seqsim::surface_centroid(mesh_, face_areas_);
  });
}

const Eigen::VectorXd& FrameContext::face_areas() const {
  compute_areas();
  return face_areas_;
}

double FrameContext::total_area() const {
  compute_areas();
  return total_area_;
}

const Eigen::Vector3d& FrameContext::surface_centroid() const {
  compute_areas();
  return centroid_;
}

}  // namespace seqsim
