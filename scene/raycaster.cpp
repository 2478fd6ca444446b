#include "scene/raycaster.h"

#include <stdexcept>
#include <string>

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

namespace utx::scene {
namespace {

// Embree requires FTZ/DAZ on every thread that traces; TBB workers are not under our control, so
// every query sets them once per thread.
void ensure_flush_to_zero() {
  thread_local bool done = false;
  if (!done) {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
    done = true;
  }
}

void report_embree_error(void*, RTCError code, const char* message) {
  // Called by Embree on its own threads: remember nothing, the failing call returns an error we check.
  (void)code;
  (void)message;
}

RTCRayHit make_ray(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_near, float t_far) {
  RTCRayHit rh{};
  rh.ray.org_x = o.x();
  rh.ray.org_y = o.y();
  rh.ray.org_z = o.z();
  rh.ray.dir_x = d.x();
  rh.ray.dir_y = d.y();
  rh.ray.dir_z = d.z();
  rh.ray.tnear = t_near;
  rh.ray.tfar = t_far;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

RayHit to_hit(const RTCRayHit& rh) {
  RayHit hit;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
  hit.t = rh.ray.tfar;
  hit.mesh = rh.hit.geomID;
  hit.face = rh.hit.primID;
  hit.u = rh.hit.u;
  hit.v = rh.hit.v;
  return hit;
}

}  // namespace

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::uint32_t meshes = 0;
  bool committed = false;

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("ray caster: " + what + " (Embree error " + std::to_string(rtcGetDeviceError(device)) + ")");
  }
};

RayCaster::RayCaster() : impl_(std::make_unique<Impl>()) {
  ensure_flush_to_zero();
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw std::runtime_error("ray caster: cannot create an Embree device");
  rtcSetDeviceErrorFunction(impl_->device, report_embree_error, nullptr);
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
}

RayCaster::~RayCaster() {
  if (impl_->scene) rtcReleaseScene(impl_->scene);
  if (impl_->device) rtcReleaseDevice(impl_->device);
}

std::uint32_t RayCaster::add_mesh(const TriangleMesh& mesh) {
  if (impl_->committed) throw std::logic_error("ray caster: add_mesh after commit");
  RTCGeometry geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), mesh.vertices.size()));
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(unsigned), mesh.faces.size()));
  if ((!vertices && !mesh.vertices.empty()) || (!indices && !mesh.faces.empty())) {
    rtcReleaseGeometry(geometry);
    impl_->fail("cannot allocate geometry buffers");
  }
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) vertices[3 * i + k] = mesh.vertices[i][k];
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) indices[3 * f + k] = mesh.faces[f][k];
  rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
  rtcCommitGeometry(geometry);
  // Geometry ids are assigned in attach order, which is what RayHit::mesh promises.
  const unsigned id = rtcAttachGeometry(impl_->scene, geometry);
  rtcReleaseGeometry(geometry);
  if (id != impl_->meshes) impl_->fail("unexpected geometry id");
  return impl_->meshes++;
}

void RayCaster::commit() {
  ensure_flush_to_zero();
  rtcCommitScene(impl_->scene);
  if (rtcGetDeviceError(impl_->device) != RTC_ERROR_NONE) impl_->fail("scene build failed");
  impl_->committed = true;
}

RayHit RayCaster::intersect(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_near, float t_far) const {
  if (!impl_->committed) throw std::logic_error("ray caster: intersect before commit");
  ensure_flush_to_zero();
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh = make_ray(origin, direction, t_near, t_far);
  rtcIntersect1(impl_->scene, &context, &rh);
  return to_hit(rh);
}

bool RayCaster::occluded(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_near, float t_far) const {
  if (!impl_->committed) throw std::logic_error("ray caster: occluded before commit");
  ensure_flush_to_zero();
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray = make_ray(origin, direction, t_near, t_far).ray;
  rtcOccluded1(impl_->scene, &context, &ray);
  // Embree marks an occluded ray by setting tfar to -inf.
  return ray.tfar < 0;
}

void RayCaster::intersect_many(const std::vector<Eigen::Vector3f>& origins, const std::vector<Eigen::Vector3f>& directions,
                               float t_near, float t_far, std::vector<RayHit>& hits) const {
  if (origins.size() != directions.size()) throw std::invalid_argument("ray caster: origins and directions differ in length");
  if (!impl_->committed) throw std::logic_error("ray caster: intersect before commit");
  ensure_flush_to_zero();
  hits.resize(origins.size());
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  constexpr std::size_t kBatch = 256;
  RTCRayHit batch[kBatch];
  for (std::size_t begin = 0; begin < origins.size(); begin += kBatch) {
    const std::size_t n = std::min(kBatch, origins.size() - begin);
    for (std::size_t i = 0; i < n; ++i) batch[i] = make_ray(origins[begin + i], directions[begin + i], t_near, t_far);
    rtcIntersect1M(impl_->scene, &context, batch, static_cast<unsigned>(n), sizeof(RTCRayHit));
    for (std::size_t i = 0; i < n; ++i) hits[begin + i] = to_hit(batch[i]);
  }
}

}  // namespace utx::scene
