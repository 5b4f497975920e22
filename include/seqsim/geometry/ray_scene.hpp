#pragma once
/// \file
/// Closest-hit ray casting on a triangle mesh with Embree 3, in a small RAII wrapper, and a
/// pool that reuses scenes across frames of one topology (vertex buffer update + BVH refit).

#include <cstddef>
#include <cstdint>
#include <memory>

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim {

/// One ray: origin, unit direction, and the interval [t_near, t_far) searched for a hit.
struct Ray {
  float origin[3];
  float direction[3];
  float t_near = 0.0f;
  float t_far = 0.0f;  ///< set by the caller (e.g. infinity)
};

/// The closest hit of a ray: face index, or -1 when it missed; distance along the unit direction.
struct RayHit {
  int face = -1;
  float distance = 0.0f;
};

struct EmbreeDevice;

/// An Embree scene holding one triangle mesh; closest-hit queries are thread-safe.
/// Built with RTC_BUILD_QUALITY_REFIT when \p refittable, so that update_vertices() refits the
/// BVH instead of rebuilding it (cheaper to build, possibly slower rays after large motion:
/// see docs/descriptors-pose-oblivious.md, "Measured").
class RayScene {
 public:
  /// \throw NumericalError when Embree rejects the mesh or fails to build. \pre F indexes V.
  explicit RayScene(const TriangleSoup& mesh, bool refittable = true);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  /// Copies new positions of the same vertices into the vertex buffer and recommits the scene:
  /// a BVH refit for a refittable scene, a rebuild otherwise. \pre V.rows() == vertex_count().
  void update_vertices(const Vertices& V);

  /// Closest hits of \p count rays (any count; cast one by one with rtcIntersect1, which was
  /// faster than streams or packets for the spread cones of the shape diameter).
  void intersect(const Ray* rays, RayHit* hits, std::size_t count) const;

  Eigen::Index vertex_count() const { return vertex_count_; }
  const Faces& faces() const { return faces_; }
  bool refittable() const { return refittable_; }

 private:
  void commit();

  std::shared_ptr<EmbreeDevice> device_;
  void* scene_ = nullptr;     // RTCScene
  void* geometry_ = nullptr;  // RTCGeometry, owned by the scene
  Eigen::Index vertex_count_ = 0;
  Faces faces_;  // the topology, to match frames in the pool
  bool refittable_ = true;
};

/// Scenes kept for reuse. acquire() hands out a scene for a mesh: an idle one with the same faces
/// gets the new vertex positions (refit), otherwise a new one is built. The returned pointer gives
/// the scene back to the pool when its last copy goes. Thread-safe: frames computed in parallel
/// each hold their own scene, and a topology-preserving sequence keeps about as many scenes as
/// frames in flight, each refitted frame after frame.
class RayScenePool {
 public:
  /// \param refit reuse scenes of the same topology (false: build a new scene for every mesh).
  /// \param max_idle scenes kept while not in use; more are released.
  explicit RayScenePool(bool refit = true, std::size_t max_idle = 8);

  std::shared_ptr<const RayScene> acquire(const TriangleSoup& mesh);

  /// Counts since construction, for tests and benchmarks.
  std::size_t builds() const;
  std::size_t refits() const;

  /// The process-wide pool used for frames (see shared_ray_scene()).
  static RayScenePool& frames();

 private:
  struct State;
  std::shared_ptr<State> state_;  // shared with the scenes' deleters, so it outlives them
};

}  // namespace seqsim
