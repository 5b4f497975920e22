#include "seqsim/geometry/ray_scene.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "seqsim/core/error.hpp"

namespace seqsim {

namespace {
// Embree reports errors through a callback; the message is kept per thread and turned into an
// exception by check() right after the call that failed.
thread_local std::string last_embree_error;

void record_embree_error(void*, RTCError code, const char* message) {
  last_embree_error = "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (message ? message : "");
}
}  // namespace

/// The Embree device, shared by every scene (and released after the last one).
struct EmbreeDevice {
  RTCDevice device = nullptr;
  EmbreeDevice() {
    device = rtcNewDevice(nullptr);
    if (!device) throw NumericalError("Embree: cannot create a device (error " +
                                      std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
    rtcSetDeviceErrorFunction(device, record_embree_error, nullptr);
  }
  ~EmbreeDevice() { rtcReleaseDevice(device); }
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;

  void check(const char* what) const {
    const RTCError code = rtcGetDeviceError(device);
    if (code != RTC_ERROR_NONE)
      throw NumericalError(std::string("Embree failed to ") + what + ": " +
                           (last_embree_error.empty() ? "error " + std::to_string(static_cast<int>(code))
                                                      : last_embree_error));
  }

  static std::shared_ptr<EmbreeDevice> shared() {
    static std::mutex mutex;
    static std::weak_ptr<EmbreeDevice> current;
    std::lock_guard<std::mutex> lock(mutex);
    std::shared_ptr<EmbreeDevice> device = current.lock();
    if (!device) {
      device = std::make_shared<EmbreeDevice>();
      current = device;
    }
    return device;
  }
};

RayScene::RayScene(const TriangleSoup& mesh, bool refittable)
    : device_(EmbreeDevice::shared()), vertex_count_(mesh.V.rows()), faces_(mesh.F), refittable_(refittable) {
  if (mesh.V.rows() == 0 || mesh.F.rows() == 0) throw NumericalError("ray scene: the mesh has no triangles");
  RTCScene scene = rtcNewScene(device_->device);
  device_->check("create a scene");
  scene_ = scene;
  // ROBUST: watertight intersection, so a ray through an edge or a vertex does not slip between
  // the triangles (a spurious miss, seen with the default on an icosphere).
  // Refitting needs all three of: a DYNAMIC scene of LOW build quality (Embree's two-level build,
  // one BVH per geometry) and a geometry of REFIT quality, whose own BVH is then built with SAH
  // once and refitted on later commits. With any of them missing a commit rebuilds from scratch
  // (measured on elephant-gallop, 85k faces: 1.7 ms per refit against 44-56 ms per rebuild).
  if (refittable) {
    rtcSetSceneFlags(scene, static_cast<RTCSceneFlags>(RTC_SCENE_FLAG_DYNAMIC | RTC_SCENE_FLAG_ROBUST));
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_LOW);
  } else {
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
  }
  RTCGeometry geometry = rtcNewGeometry(device_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  // REFIT: "uses a BVH refitting approach when changing only the vertex buffer" (Embree 3 API).
  rtcSetGeometryBuildQuality(geometry, refittable ? RTC_BUILD_QUALITY_REFIT : RTC_BUILD_QUALITY_MEDIUM);
  // Buffers made by rtcSetNewGeometryBuffer are padded so the last vertex is readable with a
  // 16-byte load, which a shared buffer of packed floats would not be.
  rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                          static_cast<std::size_t>(mesh.V.rows()));
  auto* index = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned),
                                                               static_cast<std::size_t>(mesh.F.rows())));
  device_->check("allocate the mesh buffers");
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) index[3 * f + k] = static_cast<unsigned>(mesh.F(f, k));
  geometry_ = geometry;
  rtcAttachGeometry(scene, geometry);
  rtcReleaseGeometry(geometry);  // the scene keeps it
  update_vertices(mesh.V);
}

RayScene::~RayScene() {
  if (scene_) rtcReleaseScene(static_cast<RTCScene>(scene_));
}

void RayScene::update_vertices(const Vertices& V) {
  auto geometry = static_cast<RTCGeometry>(geometry_);
  auto* buffer = static_cast<float*>(rtcGetGeometryBufferData(geometry, RTC_BUFFER_TYPE_VERTEX, 0));
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (int k = 0; k < 3; ++k) buffer[3 * i + k] = static_cast<float>(V(i, k));
  rtcUpdateGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0);
  commit();
}

void RayScene::commit() {
  rtcCommitGeometry(static_cast<RTCGeometry>(geometry_));
  rtcCommitScene(static_cast<RTCScene>(scene_));
  device_->check("build the ray scene");
}

void RayScene::intersect(const Ray* rays, RayHit* hits, std::size_t count) const {
  // One ray at a time (rtcIntersect1). A cone's rays share their origin but spread over 120
  // degrees, too little alike for packets: on the crane frame rtcIntersect1M streams of a cone's
  // 50 rays and rtcIntersect16 packets (also of rays sorted by direction over blocks of
  // neighbouring vertices) were 15-30% slower than single rays, and the hits are the same.
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit r;
  for (std::size_t k = 0; k < count; ++k) {
    const Ray& ray = rays[k];
    r.ray.org_x = ray.origin[0];
    r.ray.org_y = ray.origin[1];
    r.ray.org_z = ray.origin[2];
    r.ray.dir_x = ray.direction[0];
    r.ray.dir_y = ray.direction[1];
    r.ray.dir_z = ray.direction[2];
    r.ray.tnear = ray.t_near;
    r.ray.tfar = ray.t_far;
    r.ray.time = 0.0f;
    r.ray.mask = 0xFFFFFFFFu;
    r.ray.id = 0;
    r.ray.flags = 0;
    r.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    r.hit.primID = RTC_INVALID_GEOMETRY_ID;
    r.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(static_cast<RTCScene>(scene_), &context, &r);
    RayHit& hit = hits[k];
    if (r.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
      hit.face = -1;
      hit.distance = 0.0f;
    } else {
      hit.face = static_cast<int>(r.hit.primID);
      hit.distance = r.ray.tfar;
    }
  }
}

struct RayScenePool::State {
  bool refit;
  std::size_t max_idle;
  std::mutex mutex;
  std::vector<std::unique_ptr<RayScene>> idle;  // most recently returned last
  std::size_t builds = 0;
  std::size_t refits = 0;
};

RayScenePool::RayScenePool(bool refit, std::size_t max_idle) : state_(std::make_shared<State>()) {
  state_->refit = refit;
  state_->max_idle = max_idle;
}

std::shared_ptr<const RayScene> RayScenePool::acquire(const TriangleSoup& mesh) {
  std::unique_ptr<RayScene> scene;
  if (state_->refit) {
    std::lock_guard<std::mutex> lock(state_->mutex);
    auto& idle = state_->idle;
    for (auto it = idle.rbegin(); it != idle.rend(); ++it) {
      const Faces& faces = (*it)->faces();
      if (faces.rows() == mesh.F.rows() && (*it)->vertex_count() == mesh.V.rows() &&
          std::memcmp(faces.data(), mesh.F.data(), sizeof(int) * static_cast<std::size_t>(faces.size())) == 0) {
        scene = std::move(*it);
        idle.erase(std::next(it).base());
        ++state_->refits;
        break;
      }
    }
  }
  if (scene) {
    scene->update_vertices(mesh.V);  // outside the lock: refits of different frames run in parallel
  } else {
    scene = std::make_unique<RayScene>(mesh, state_->refit);
    std::lock_guard<std::mutex> lock(state_->mutex);
    ++state_->builds;
  }
  std::weak_ptr<State> pool = state_;
  return std::shared_ptr<const RayScene>(scene.release(), [pool](const RayScene* returned) {
    std::unique_ptr<RayScene> owned(const_cast<RayScene*>(returned));
    const std::shared_ptr<State> state = pool.lock();
    if (!state || !state->refit) return;
    std::lock_guard<std::mutex> lock(state->mutex);
    state->idle.push_back(std::move(owned));
    if (state->idle.size() > state->max_idle) state->idle.erase(state->idle.begin());
  });
}

std::size_t RayScenePool::builds() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->builds;
}

std::size_t RayScenePool::refits() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->refits;
}

RayScenePool& RayScenePool::frames() {
  static RayScenePool pool(true, 8);
  return pool;
}

}  // namespace seqsim
