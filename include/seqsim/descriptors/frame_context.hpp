#pragma once
/// \file
/// Everything a descriptor may read about one frame, with shared intermediates computed once.

#include <any>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <typeindex>

#include "seqsim/core/axis.hpp"
#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

/// Scales and axes fixed once per run, from the run's first frame that reads, so that every
/// frame of a run is measured in the same units.
struct RunReference {
  /// The length unit L: centroid_ball_diameter() of the first frame. Invariant to rigid motion
  /// and proportional to scale, so descriptors binned in units of L are invariant to rigid
  /// motion and to a uniform scaling of the whole run.
  double length = 0.0;
  /// Bounding-box side lengths of the first frame (e.g. to choose a voxel size).
  Eigen::Vector3d first_frame_extent = Eigen::Vector3d::Zero();
  /// The up axis; y is the convention of OBJ files and of the captures.
  Axis up_axis = Axis::Y;
  /// The first frame itself, for run-level data learned from it (the spectral family's GMM
  /// dictionary and signature grid; a template taken from the run). Null when the reference was
  /// made from a length alone. Shared, so copies of the reference cost a pointer.
  std::shared_ptr<const TriangleSoup> first_frame;

  /// The reference a run whose first frame is \p mesh gets. \pre positive area.
  static RunReference from_first_frame(const TriangleSoup& mesh, Axis up_axis = Axis::Y);
};

/// One frame as descriptors see it. Intermediates are computed on first use, at most once,
/// so that many descriptors share one computation (thread-safe).
class FrameContext {
 public:
  /// \param seed this frame's seed, derived from the run seed and the frame index.
  FrameContext(const TriangleSoup& mesh, std::size_t frame_index, std::uint64_t seed, RunReference reference);
  /// For one-off use: a reference with length \p reference_length, this mesh's extent, up = y.
  FrameContext(const TriangleSoup& mesh, std::size_t frame_index, std::uint64_t seed, double reference_length);

  const TriangleSoup& mesh() const { return mesh_; }
  std::size_t frame_index() const { return frame_index_; }
  std::uint64_t seed() const { return seed_; }
  const RunReference& reference() const { return reference_; }
  double reference_length() const { return reference_.length; }

  /// #F triangle areas.
  const Eigen::VectorXd& face_areas() const;
  double total_area() const;
  /// Centre of mass of the surface.
  const Eigen::Vector3d& surface_centroid() const;

  /// A per-frame intermediate of type T (a voxelization, a ray scene, a Laplacian, ...), made by
  /// \p make(*this) on first request and shared by every later request for T, from any thread.
  /// Modules add intermediates this way without touching this class. If make throws, the next
  /// request tries again.
  template <class T, class Make>
  const T& shared(Make&& make) const {
    std::shared_ptr<SharedSlot> slot;
    {
      std::lock_guard<std::mutex> lock(slots_mutex_);
      auto& entry = slots_[std::type_index(typeid(T))];
      if (!entry) entry = std::make_shared<SharedSlot>();
      slot = entry;
    }
    std::call_once(slot->once, [&] { slot->value = std::make_shared<T>(make(*this)); });
    return *std::static_pointer_cast<const T>(slot->value);
  }

 private:
  struct SharedSlot {
    std::once_flag once;
    std::shared_ptr<const void> value;
  };
  void compute_areas() const;

  const TriangleSoup& mesh_;
  std::size_t frame_index_;
  std::uint64_t seed_;
  RunReference reference_;

  mutable std::once_flag areas_once_;
  mutable Eigen::VectorXd face_areas_;
  mutable double total_area_ = 0.0;
  mutable Eigen::Vector3d centroid_ = Eigen::Vector3d::Zero();
  mutable std::mutex slots_mutex_;
  mutable std::map<std::type_index, std::shared_ptr<SharedSlot>> slots_;
};

}  // namespace seqsim
