#include "seqsim/descriptors/frame_context.hpp"

namespace seqsim {

RunReference RunReference::from_first_frame(const TriangleSoup& mesh, Axis up_axis) {
  RunReference reference;
  reference.length = centroid_ball_diameter(mesh);
  reference.first_frame_extent = bounding_box_extent(mesh);
  reference.up_axis = up_axis;
  return reference;
}

std::shared_ptr<const RunContext> RunContext::from_first_frame(const TriangleSoup& first_frame, Axis up_axis) {
  return std::make_shared<const RunContext>(RunReference::from_first_frame(first_frame, up_axis), first_frame);
}

RunContext::RunContext(RunReference reference, TriangleSoup first_frame)
    : reference_(reference), first_mesh_(std::move(first_frame)) {
  first_frame_.reset(new FrameContext(first_mesh_, this));
}

RunContext::~RunContext() = default;

FrameContext::FrameContext(const TriangleSoup& mesh, std::size_t frame_index, std::uint64_t seed,
                           std::shared_ptr<const RunContext> run)
    : mesh_(mesh), frame_index_(frame_index), seed_(seed), owned_run_(std::move(run)), run_(owned_run_.get()) {}

FrameContext::FrameContext(const TriangleSoup& mesh, std::size_t frame_index, std::uint64_t seed,
                           double reference_length)
    : FrameContext(mesh, frame_index, seed,
                   std::make_shared<const RunContext>(
                       RunReference{reference_length, bounding_box_extent(mesh), Axis::Y}, mesh)) {}

FrameContext::FrameContext(const TriangleSoup& mesh, const RunContext* run)
    : mesh_(mesh), frame_index_(0), seed_(0), run_(run) {}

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
