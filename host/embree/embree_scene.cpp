// embree_scene.cpp: see embree_scene.h.
#include "embree/embree_scene.h"

#include <chrono>

#include "render/host_shading.h"
#include "scene/floating_origin.h"

namespace raytree {
namespace {

// What every query hands Embree's callbacks: Embree passes them the context pointer it was given, so the context
// can carry the query's own data after it (Embree's documented extension of RTCIntersectContext).
struct QueryContext {
  RTCIntersectContext rtc;  // first, so a pointer to it is a pointer to the whole
  const SceneGeometry* g;   // what the kernels' tests read, with the query's SDF counters
};

QueryContext query_context(RTCIntersectContextFlags flags, const SceneGeometry& g) {
  QueryContext ctx;
  rtcInitIntersectContext(&ctx.rtc);
  ctx.rtc.flags = flags;
  ctx.g = &g;
  return ctx;
}

// Lane i of an N-wide ray against primitive `prim` of a user geometry: the kernels' intersect_prim, within the lane's
// [tnear, tfar]; on a hit, *hit holds it.
int user_lane(const RTCIntersectContext* context, const void* user, unsigned prim, RTCRayN* ray, unsigned N, unsigned i,
              Hit* hit) {
  const SceneGeometry& g = *reinterpret_cast<const QueryContext*>(context)->g;
  uint kind = static_cast<const EmbreeScene::UserKind*>(user)->kind;
  float3 o = make_float3(RTCRayN_org_x(ray, N, i), RTCRayN_org_y(ray, N, i), RTCRayN_org_z(ray, N, i));
  float3 d = make_float3(RTCRayN_dir_x(ray, N, i), RTCRayN_dir_y(ray, N, i), RTCRayN_dir_z(ray, N, i));
  float tmax = RTCRayN_tfar(ray, N, i);
  return intersect_prim(g, prim_ref(kind, prim), o, d, triangle_ray(d), RTCRayN_tnear(ray, N, i), &tmax, hit);
}

void user_intersect(const RTCIntersectFunctionNArguments* args) {
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
  RTCHitN* rtc_hit = RTCRayHitN_HitN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    Hit hit;
    if (!args->valid[i] || !user_lane(args->context, args->geometryUserPtr, args->primID, ray, args->N, i, &hit))
      continue;
    RTCRayN_tfar(ray, args->N, i) = hit.t;
    RTCHitN_u(rtc_hit, args->N, i) = hit.u;
    RTCHitN_v(rtc_hit, args->N, i) = hit.v;
    RTCHitN_primID(rtc_hit, args->N, i) = args->primID;
    RTCHitN_geomID(rtc_hit, args->N, i) = args->geomID;
    RTCHitN_instID(rtc_hit, args->N, i, 0) = args->context->instID[0];
  }
}

void user_occluded(const RTCOccludedFunctionNArguments* args) {
  for (unsigned i = 0; i < args->N; ++i) {
    Hit hit;
    if (args->valid[i] && user_lane(args->context, args->geometryUserPtr, args->primID, args->ray, args->N, i, &hit))
      RTCRayN_tfar(args->ray, args->N, i) = -INFINITY;
  }
}

// The primitive's box (kinds.h prim_bounds), widened if asked by a few ulps of its largest coordinate.
void user_bounds(const RTCBoundsFunctionArguments* args) {
  const auto* u = static_cast<const EmbreeScene::UserKind*>(args->geometryUserPtr);
  PrimBounds b = prim_bounds_of(*u->scene, prim_ref(u->kind, args->primID));
  if (u->widened) {
    float m = 0.0f;
    for (const glm::vec3& p : {b.lo, b.hi})
      m = std::fmax(m, std::fmax(std::fabs(p.x), std::fmax(std::fabs(p.y), std::fabs(p.z))));
    float pad = 1e-6f * m + 1e-30f;
    b.lo -= glm::vec3(pad);
    b.hi += glm::vec3(pad);
  }
  RTCBounds* out = args->bounds_o;
  out->lower_x = b.lo.x, out->lower_y = b.lo.y, out->lower_z = b.lo.z;
  out->upper_x = b.hi.x, out->upper_y = b.hi.y, out->upper_z = b.hi.z;
}

}  // namespace

EmbreeScene::EmbreeScene(const EmbreeDevice& device, const Scene& scene, bool watertight_triangles)
    : s_(scene), g_(host_geometry(scene)) {
  check_float_extent(scene);  // the scenes the OpenCL path takes (its rtcBuildBVH asserts on a wider one)
  scene_ = rtcNewScene(device.get());
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  for_each_prim_kind(scene, [&](const PrimKind& k, const auto& prims) {  // geometry id = kind, so hits name it
    if (!k.bounded || prims.empty()) return;
    if (k.kind == PRIM_TRIANGLE && !watertight_triangles)
      attach_triangles(device);
    else
      attach_user_geometry(device, k.kind, prims.size(), k.kind == PRIM_TRIANGLE);
  });
  auto t0 = std::chrono::steady_clock::now();
  rtcCommitScene(scene_);
  commit_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  device.check("rtcCommitScene");
}

EmbreeScene::~EmbreeScene() { rtcReleaseScene(scene_); }

void EmbreeScene::attach_triangles(const EmbreeDevice& device) {
  const Scene& scene = s_;
  RTCGeometry g = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
  size_t n = scene.triangles.size();
  auto* v = static_cast<float*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * n));
  auto* idx = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), n));
  device.check("rtcSetNewGeometryBuffer");
  for (size_t i = 0; i < n; ++i) {
    const float4* p[3] = {&scene.triangles[i].v0, &scene.triangles[i].v1, &scene.triangles[i].v2};
    for (int k = 0; k < 3; ++k) {
      v[9 * i + 3 * k + 0] = p[k]->x;
      v[9 * i + 3 * k + 1] = p[k]->y;
      v[9 * i + 3 * k + 2] = p[k]->z;
      idx[3 * i + k] = unsigned(3 * i + k);
    }
  }
  rtcCommitGeometry(g);
  rtcAttachGeometryByID(scene_, g, PRIM_TRIANGLE);
  rtcReleaseGeometry(g);
}

void EmbreeScene::attach_user_geometry(const EmbreeDevice& device, uint kind, size_t count, bool widened) {
  users_[kind] = UserKind{&s_, kind, widened};
  RTCGeometry g = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(g, unsigned(count));
  rtcSetGeometryUserData(g, &users_[kind]);
  rtcSetGeometryBoundsFunction(g, user_bounds, nullptr);
  rtcSetGeometryIntersectFunction(g, user_intersect);
  rtcSetGeometryOccludedFunction(g, user_occluded);
  rtcCommitGeometry(g);
  rtcAttachGeometryByID(scene_, g, kind);
  rtcReleaseGeometry(g);
}

namespace {

RTCRay to_rtc(const Ray& r) {
  RTCRay out{};
  out.org_x = r.org.x, out.org_y = r.org.y, out.org_z = r.org.z, out.tnear = r.org.w;
  out.dir_x = r.dir.x, out.dir_y = r.dir.y, out.dir_z = r.dir.z, out.tfar = r.dir.w;
  out.mask = 0xffffffffu;
  out.flags = 0;
  return out;
}

// Lane i of a packet of 16 rays.
template <class Ray16>
void set_lane(Ray16& out, int i, const Ray& r) {
  out.org_x[i] = r.org.x, out.org_y[i] = r.org.y, out.org_z[i] = r.org.z, out.tnear[i] = r.org.w;
  out.dir_x[i] = r.dir.x, out.dir_y[i] = r.dir.y, out.dir_z[i] = r.dir.z, out.tfar[i] = r.dir.w;
  out.time[i] = 0.0f;
  out.mask[i] = 0xffffffffu;
  out.id[i] = 0;
  out.flags[i] = 0;
}

// An inactive lane, marked in the ray too (tnear > tfar): without native 16-wide packets (AVX-512), Embree
// traces rtcIntersect16/rtcOccluded16 through its ray-stream path, which reads activity from the rays.
template <class Ray16>
void set_inactive_lane(Ray16& out, int i) {
  set_lane(out, i, Ray{make_float4(0, 0, 0, INFINITY), make_float4(1, 0, 0, -INFINITY)});
}

bool is_valid(const Ray& r) { return ray_is_valid(to_float3(r.org), to_float3(r.dir), r.org.w, r.dir.w); }

Hit miss(const Ray& r) { return Hit{r.dir.w, PRIM_NONE, 0.0f, 0.0f}; }

// A hit of Embree's: its geometry id is the primitive kind (EmbreeScene's constructor).
Hit embree_hit(unsigned geom_id, unsigned prim_id, float t, float u, float v) {
  return Hit{t, prim_ref(geom_id, prim_id), u, v};
}

// The planes (which Embree's scene does not hold) within the ray's tmin and hit->t, by the kernels' intersect_planes:
// the closest into *hit, or with any_hit the first. Returns whether one was hit.
bool plane_hit(const SceneGeometry& g, const Ray& ray, Hit* hit, int any_hit) {
  float tmax = hit->t;
  return intersect_planes(g, to_float3(ray.org), to_float3(ray.dir), ray.org.w, &tmax, hit, any_hit);
}

}  // namespace

SceneGeometry EmbreeScene::geometry(uint* sdf_counters) const {
  SceneGeometry g = g_;
  g.sdf_counters = sdf_counters;
  g.traversal = traverse;
  g.traversal_scene = this;
  return g;
}

Hit EmbreeScene::traverse(const void* scene, const SceneGeometry* g, Ray ray, int any_hit) {
  return static_cast<const EmbreeScene*>(scene)->trace(ray, any_hit, RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT, *g);
}

Hit EmbreeScene::intersect(const Ray& ray, int any_hit, RTCIntersectContextFlags flags, uint* sdf_counters) const {
  SceneGeometry g = g_;
  g.sdf_counters = sdf_counters;
  return trace(ray, any_hit, flags, g);
}

// The closest hit by Embree, then the planes; any hit: the planes first, then Embree.
Hit EmbreeScene::trace(const Ray& ray, int any_hit, RTCIntersectContextFlags flags, const SceneGeometry& g) const {
  Hit hit = miss(ray);
  if (!is_valid(ray)) return any_hit ? occlusion_hit(ray, false) : hit;
  QueryContext ctx = query_context(flags, g);
  if (any_hit) {
    if (plane_hit(g, ray, &hit, 1)) return occlusion_hit(ray, true);
    RTCRay r = to_rtc(ray);
    rtcOccluded1(scene_, &ctx.rtc, &r);
    return occlusion_hit(ray, r.tfar < 0.0f);
  }
  RTCRayHit rh{};
  rh.ray = to_rtc(ray);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &ctx.rtc, &rh);
  if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID)
    hit = embree_hit(rh.hit.geomID, rh.hit.primID, rh.ray.tfar, rh.hit.u, rh.hit.v);
  plane_hit(g, ray, &hit, 0);
  return hit;
}

void EmbreeScene::intersect_closest16(const int* valid, const Ray* rays, Hit* hits,
                                      RTCIntersectContextFlags flags) const {
  RTCRayHit16 rh;
  alignas(64) int active[16];  // rtcIntersect16 and rtcOccluded16 want the mask 64-byte aligned
  for (int i = 0; i < 16; ++i) {
    active[i] = valid[i] && is_valid(rays[i]) ? -1 : 0;
    if (valid[i]) hits[i] = miss(rays[i]);
    if (active[i])
      set_lane(rh.ray, i, rays[i]);
    else
      set_inactive_lane(rh.ray, i);
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  QueryContext ctx = query_context(flags, g_);
  rtcIntersect16(active, scene_, &ctx.rtc, &rh);
  for (int i = 0; i < 16; ++i) {
    if (!active[i]) continue;
    if (rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID)
      hits[i] = embree_hit(rh.hit.geomID[i], rh.hit.primID[i], rh.ray.tfar[i], rh.hit.u[i], rh.hit.v[i]);
    plane_hit(g_, rays[i], &hits[i], 0);
  }
}

void EmbreeScene::occluded16(const int* valid, const Ray* rays, bool* occluded, RTCIntersectContextFlags flags) const {
  RTCRay16 r;
  alignas(64) int active[16];  // rtcIntersect16 and rtcOccluded16 want the mask 64-byte aligned
  for (int i = 0; i < 16; ++i) {
    active[i] = 0;
    set_inactive_lane(r, i);
    if (!valid[i]) continue;
    occluded[i] = false;
    Hit plane = miss(rays[i]);
    if (!is_valid(rays[i])) continue;
    if (plane_hit(g_, rays[i], &plane, 1)) {
      occluded[i] = true;
      continue;
    }
    active[i] = -1;
    set_lane(r, i, rays[i]);
  }
  QueryContext ctx = query_context(flags, g_);
  rtcOccluded16(active, scene_, &ctx.rtc, &r);
  for (int i = 0; i < 16; ++i)
    if (active[i]) occluded[i] = r.tfar[i] < 0.0f;
}

}  // namespace raytree
