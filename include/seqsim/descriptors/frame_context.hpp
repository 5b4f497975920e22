#pragma once
/// \file
/// Everything a descriptor may read about one frame and its run, with shared products computed once.

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "seqsim/core/axis.hpp"
#include "seqsim/core/product_cache.hpp"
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

  /// The reference a run whose first frame is \p mesh gets. \pre positive area.
  static RunReference from_first_frame(const TriangleSoup& mesh, Axis up_axis = Axis::Y);
};

class FrameContext;

/// Run-level state, owned by the run (run_sequence makes one when its first frame reads) and
/// handed to every frame's context: the reference, the first frame, and the products families
/// prepare once per run from them (the spectral signature grid and GMM dictionaries, prepared
/// templates), under the one rule of ProductCache. Nothing run-level is process-global.
class RunContext {
 public:
  /// The run whose first frame that reads is \p first_frame. \pre positive area.
  static std::shared_ptr<const RunContext> from_first_frame(const TriangleSoup& first_frame, Axis up_axis = Axis::Y);
  /// A run with the given units whose first frame is \p first_frame.
  RunContext(RunReference reference, TriangleSoup first_frame);
  ~RunContext();
  RunContext(const RunContext&) = delete;
  RunContext& operator=(const RunContext&) = delete;

  const RunReference& reference() const { return reference_; }
  /// The first frame as a frame of the run (index 0, seed 0): what run-level products learn from.
  const FrameContext& first_frame() const { return *first_frame_; }

  /// A run-level product of type T for \p key (see ProductCache), made by \p make().
  template <class T, class Make>
  const T& product(const std::string& key, Make&& make) const {
    return products_.get<T>(key, std::forward<Make>(make));
  }
  /// The run-level products of type T made so far, with their keys (ProductCache::made): what a
  /// run shared among processes sends from the one that prepared them.
  template <class T>
  std::vector<std::pair<std::string, std::shared_ptr<const T>>> made_products() const {
    return products_.made<T>();
  }
  /// Gives the run the product of type T for \p key, as if it had made it (ProductCache::provide).
  template <class T>
  void provide_product(const std::string& key, T value) const {
    products_.provide<T>(key, std::move(value));
  }

 private:
  RunReference reference_;
  TriangleSoup first_mesh_;
  std::unique_ptr<FrameContext> first_frame_;
  ProductCache products_;
};

/// One frame as descriptors see it, with the run it belongs to. Intermediates are computed on
/// first use, at most once, so that many descriptors share one computation (thread-safe).
class FrameContext {
 public:
  /// \param seed this frame's seed; the pipeline gives every frame of a run the same one,
  /// frame_seed(run seed) (core/random.hpp).
  FrameContext(const TriangleSoup& mesh, std::size_t frame_index, std::uint64_t seed,
               std::shared_ptr<const RunContext> run);
  /// For one-off use: a run of its own, with length \p reference_length, up = y, whose first
  /// frame is this mesh.
  FrameContext(const TriangleSoup& mesh, std::size_t frame_index, std::uint64_t seed, double reference_length);

  const TriangleSoup& mesh() const { return mesh_; }
  std::size_t frame_index() const { return frame_index_; }
  std::uint64_t seed() const { return seed_; }
  const RunContext& run() const { return *run_; }
  const RunReference& reference() const { return run_->reference(); }
  double reference_length() const { return run_->reference().length; }

  /// #F triangle areas.
  const Eigen::VectorXd& face_areas() const;
  double total_area() const;
  /// Centre of mass of the surface.
  const Eigen::Vector3d& surface_centroid() const;

  /// A per-frame product of type T for options key \p key (a voxelization at one resolution,
  /// the DF values of one set of options, an eigenbasis, ...), made by \p make() once however
  /// many descriptors ask (see ProductCache: an exception is stored and every asker gets it).
  /// Modules add products this way without touching this class; a product without options has
  /// the empty key.
  template <class T, class Make>
  const T& product(const std::string& key, Make&& make) const {
    return products_.get<T>(key, std::forward<Make>(make));
  }

 private:
  friend class RunContext;
  /// The first frame of \p run, held by the run itself.
  FrameContext(const TriangleSoup& mesh, const RunContext* run);
  void compute_areas() const;

  const TriangleSoup& mesh_;
  std::size_t frame_index_;
  std::uint64_t seed_;
  std::shared_ptr<const RunContext> owned_run_;  // null for a run's own first frame
  const RunContext* run_;

  mutable std::once_flag areas_once_;
  mutable Eigen::VectorXd face_areas_;
  mutable double total_area_ = 0.0;
  mutable Eigen::Vector3d centroid_ = Eigen::Vector3d::Zero();
  ProductCache products_;
};

}  // namespace seqsim
