// embree_scene.cpp: see embree_scene.h.
#include "embree/embree_scene.h"

#include <chrono>

#include "kernels/bvh4.h"

namespace raytree {
namespace {

constexpr unsigned kTriangleGeom = 0, kSphereGeom = 1, kSdfGeom = 2;

// Records a user geometry's hit of lane i at distance t, with the primitive's own (u, v).
void report_hit(const RTCIntersectFunctionNArguments* args, unsigned i, float t, float u, float v) {
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, args->N);
  RTCRayN_tfar(ray, args->N, i) = t;
  RTCHitN_u(hit, args->N, i) = u;
  RTCHitN_v(hit, args->N, i) = v;
  RTCHitN_primID(hit, args->N, i) = args->primID;
  RTCHitN_geomID(hit, args->N, i) = args->geomID;
  RTCHitN_instID(hit, args->N, i, 0) = args->context->instID[0];
}

void sphere_bounds(const RTCBoundsFunctionArguments* args) {
  const Sphere& s = static_cast<const Sphere*>(args->geometryUserPtr)[args->primID];
  float r = s.center_radius.w;
  RTCBounds* b = args->bounds_o;
  b->lower_x = s.center_radius.x - r, b->lower_y = s.center_radius.y - r, b->lower_z = s.center_radius.z - r;
  b->upper_x = s.center_radius.x + r, b->upper_y = s.center_radius.y + r, b->upper_z = s.center_radius.z + r;
}

void sphere_intersect(const RTCIntersectFunctionNArguments* args) {
  const Sphere& s = static_cast<const Sphere*>(args->geometryUserPtr)[args->primID];
  for (unsigned i = 0; i < args->N; ++i) {
    if (!args->valid[i]) continue;
    RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
    float3 o =
        make_float3(RTCRayN_org_x(ray, args->N, i), RTCRayN_org_y(ray, args->N, i), RTCRayN_org_z(ray, args->N, i));
    float3 d =
        make_float3(RTCRayN_dir_x(ray, args->N, i), RTCRayN_dir_y(ray, args->N, i), RTCRayN_dir_z(ray, args->N, i));
    float t;
    if (!ray_sphere(o, d, RTCRayN_tnear(ray, args->N, i), RTCRayN_tfar(ray, args->N, i), to_float3(s.center_radius),
                    s.center_radius.w, &t))
      continue;
    report_hit(args, i, t, 0.0f, 0.0f);
  }
}

void sphere_occluded(const RTCOccludedFunctionNArguments* args) {
  const Sphere& s = static_cast<const Sphere*>(args->geometryUserPtr)[args->primID];
  for (unsigned i = 0; i < args->N; ++i) {
    if (!args->valid[i]) continue;
    RTCRayN* ray = args->ray;
    float3 o =
        make_float3(RTCRayN_org_x(ray, args->N, i), RTCRayN_org_y(ray, args->N, i), RTCRayN_org_z(ray, args->N, i));
    float3 d =
        make_float3(RTCRayN_dir_x(ray, args->N, i), RTCRayN_dir_y(ray, args->N, i), RTCRayN_dir_z(ray, args->N, i));
    float t;
    if (ray_sphere(o, d, RTCRayN_tnear(ray, args->N, i), RTCRayN_tfar(ray, args->N, i), to_float3(s.center_radius),
                   s.center_radius.w, &t))
      RTCRayN_tfar(ray, args->N, i) = -INFINITY;
  }
}

// Widened by a few ulps of the triangle's largest coordinate: Embree's box test may reject a ray that only
// touches a box, which a ray aimed exactly at a vertex does.
void triangle_bounds(const RTCBoundsFunctionArguments* args) {
  const Triangle& t = static_cast<const Triangle*>(args->geometryUserPtr)[args->primID];
  float m = 0.0f;
  for (const float4* v : {&t.v0, &t.v1, &t.v2})
    m = std::fmax(m, std::fmax(std::fabs(v->x), std::fmax(std::fabs(v->y), std::fabs(v->z))));
  float pad = 1e-6f * m + 1e-30f;
  RTCBounds* b = args->bounds_o;
  b->lower_x = std::fmin(t.v0.x, std::fmin(t.v1.x, t.v2.x)) - pad;
  b->lower_y = std::fmin(t.v0.y, std::fmin(t.v1.y, t.v2.y)) - pad;
  b->lower_z = std::fmin(t.v0.z, std::fmin(t.v1.z, t.v2.z)) - pad;
  b->upper_x = std::fmax(t.v0.x, std::fmax(t.v1.x, t.v2.x)) + pad;
  b->upper_y = std::fmax(t.v0.y, std::fmax(t.v1.y, t.v2.y)) + pad;
  b->upper_z = std::fmax(t.v0.z, std::fmax(t.v1.z, t.v2.z)) + pad;
}

// The kernels' watertight test on lane i of an N-wide ray; returns 1 with t, u, v on a hit.
int triangle_lane(const Triangle& tri, RTCRayN* ray, unsigned N, unsigned i, float* t, float* u, float* v) {
  float3 o = make_float3(RTCRayN_org_x(ray, N, i), RTCRayN_org_y(ray, N, i), RTCRayN_org_z(ray, N, i));
  float3 d = make_float3(RTCRayN_dir_x(ray, N, i), RTCRayN_dir_y(ray, N, i), RTCRayN_dir_z(ray, N, i));
  return ray_triangle(o, d, RTCRayN_tnear(ray, N, i), RTCRayN_tfar(ray, N, i), to_float3(tri.v0), to_float3(tri.v1),
                      to_float3(tri.v2), t, u, v);
}

void triangle_intersect(const RTCIntersectFunctionNArguments* args) {
  const Triangle& tri = static_cast<const Triangle*>(args->geometryUserPtr)[args->primID];
  for (unsigned i = 0; i < args->N; ++i) {
    if (!args->valid[i]) continue;
    RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
    float t, u, v;
    if (!triangle_lane(tri, ray, args->N, i, &t, &u, &v)) continue;
    report_hit(args, i, t, u, v);
  }
}

void triangle_occluded(const RTCOccludedFunctionNArguments* args) {
  const Triangle& tri = static_cast<const Triangle*>(args->geometryUserPtr)[args->primID];
  for (unsigned i = 0; i < args->N; ++i) {
    float t, u, v;
    if (args->valid[i] && triangle_lane(tri, args->ray, args->N, i, &t, &u, &v))
      RTCRayN_tfar(args->ray, args->N, i) = -INFINITY;
  }
}

void sdf_bounds(const RTCBoundsFunctionArguments* args) {
  const SdfObject& o = static_cast<const EmbreeScene::SdfUser*>(args->geometryUserPtr)->objects[args->primID];
  RTCBounds* b = args->bounds_o;
  b->lower_x = o.lo.x, b->lower_y = o.lo.y, b->lower_z = o.lo.z;
  b->upper_x = o.hi.x, b->upper_y = o.hi.y, b->upper_z = o.hi.z;
}

// The kernels' sdf_march on lane i of an N-wide ray, counted as the kernels count it.
SdfMarch sdf_lane(EmbreeScene::SdfUser* user, unsigned prim, RTCRayN* ray, unsigned N, unsigned i) {
  float3 o = make_float3(RTCRayN_org_x(ray, N, i), RTCRayN_org_y(ray, N, i), RTCRayN_org_z(ray, N, i));
  float3 d = make_float3(RTCRayN_dir_x(ray, N, i), RTCRayN_dir_y(ray, N, i), RTCRayN_dir_z(ray, N, i));
  SdfMarch m = sdf_march(user->nodes, &user->objects[prim], o, d, RTCRayN_tnear(ray, N, i), RTCRayN_tfar(ray, N, i));
  user->count(m);
  return m;
}

void sdf_intersect(const RTCIntersectFunctionNArguments* args) {
  auto* user = static_cast<EmbreeScene::SdfUser*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (!args->valid[i]) continue;
    RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
    SdfMarch m = sdf_lane(user, args->primID, ray, args->N, i);
    if (!m.hit) continue;
    report_hit(args, i, m.t, 0.0f, 0.0f);
  }
}

void sdf_occluded(const RTCOccludedFunctionNArguments* args) {
  auto* user = static_cast<EmbreeScene::SdfUser*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i)
    if (args->valid[i] && sdf_lane(user, args->primID, args->ray, args->N, i).hit)
      RTCRayN_tfar(args->ray, args->N, i) = -INFINITY;
}

}  // namespace

void EmbreeScene::SdfUser::count(const SdfMarch& m) {
  if (!m.marched) return;
  counters[COUNTER_SDF_MARCHES].fetch_add(1, std::memory_order_relaxed);
  counters[COUNTER_SDF_STEPS].fetch_add(m.steps, std::memory_order_relaxed);
  unsigned long long seen = counters[COUNTER_SDF_MAX_STEPS].load(std::memory_order_relaxed);
  while (m.steps > seen &&
         !counters[COUNTER_SDF_MAX_STEPS].compare_exchange_weak(seen, m.steps, std::memory_order_relaxed)) {
  }
  if (m.capped) counters[COUNTER_SDF_CAPPED].fetch_add(1, std::memory_order_relaxed);
}

void EmbreeScene::sdf_counters(unsigned long long* c) const {
  for (int k = 0; k < NUM_SDF_COUNTERS; ++k) c[k] = sdf_user_ ? sdf_user_->counters[k].load() : 0;
}

EmbreeScene::EmbreeScene(const EmbreeDevice& device, const Scene& scene, bool watertight_triangles) : s_(scene) {
  scene_ = rtcNewScene(device.get());
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  if (!scene.triangles.empty()) {
    if (watertight_triangles)
      attach_watertight_triangles(device);
    else
      attach_triangles(device);
  }
  if (!scene.spheres.empty()) attach_spheres(device);
  if (!scene.sdf_objects.empty()) attach_sdfs(device);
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
  rtcAttachGeometryByID(scene_, g, kTriangleGeom);
  rtcReleaseGeometry(g);
}

void EmbreeScene::attach_user_geometry(const EmbreeDevice& device, size_t count, void* data, RTCBoundsFunction bounds,
                                       RTCIntersectFunctionN intersect, RTCOccludedFunctionN occluded, unsigned id) {
  RTCGeometry g = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(g, unsigned(count));
  rtcSetGeometryUserData(g, data);
  rtcSetGeometryBoundsFunction(g, bounds, nullptr);
  rtcSetGeometryIntersectFunction(g, intersect);
  rtcSetGeometryOccludedFunction(g, occluded);
  rtcCommitGeometry(g);
  rtcAttachGeometryByID(scene_, g, id);
  rtcReleaseGeometry(g);
}

void EmbreeScene::attach_watertight_triangles(const EmbreeDevice& device) {
  attach_user_geometry(device, s_.triangles.size(), const_cast<Triangle*>(s_.triangles.data()), triangle_bounds,
                       triangle_intersect, triangle_occluded, kTriangleGeom);
}

void EmbreeScene::attach_spheres(const EmbreeDevice& device) {
  attach_user_geometry(device, s_.spheres.size(), const_cast<Sphere*>(s_.spheres.data()), sphere_bounds,
                       sphere_intersect, sphere_occluded, kSphereGeom);
}

void EmbreeScene::attach_sdfs(const EmbreeDevice& device) {
  sdf_user_ = std::make_unique<SdfUser>();
  sdf_user_->objects = s_.sdf_objects.data();
  sdf_user_->nodes = s_.sdf_nodes.data();
  attach_user_geometry(device, s_.sdf_objects.size(), sdf_user_.get(), sdf_bounds, sdf_intersect, sdf_occluded,
                       kSdfGeom);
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

Hit embree_hit(unsigned geom_id, unsigned prim_id, float t, float u, float v) {
  uint kind = geom_id == kTriangleGeom ? PRIM_TRIANGLE : (geom_id == kSphereGeom ? PRIM_SPHERE : PRIM_SDF);
  return Hit{t, prim_ref(kind, prim_id), u, v};
}

RTCIntersectContext context(RTCIntersectContextFlags flags) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = flags;
  return ctx;
}

}  // namespace

bool EmbreeScene::intersect_planes(const Ray& ray, Hit* hit) const {
  float3 o = to_float3(ray.org), d = to_float3(ray.dir);
  bool found = false;
  for (size_t i = 0; i < s_.planes.size(); ++i) {
    float t;
    if (ray_plane(o, d, ray.org.w, hit->t, s_.planes[i].normal_d, &t)) {
      *hit = Hit{t, prim_ref(PRIM_PLANE, uint(i)), 0.0f, 0.0f};
      found = true;
    }
  }
  return found;
}

// The closest hit by Embree, then the planes (which Embree's scene does not hold).
Hit EmbreeScene::intersect_closest(const Ray& ray, RTCIntersectContextFlags flags) const {
  Hit hit = miss(ray);
  if (!is_valid(ray)) return hit;
  RTCIntersectContext ctx = context(flags);
  RTCRayHit rh{};
  rh.ray = to_rtc(ray);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &ctx, &rh);
  if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID)
    hit = embree_hit(rh.hit.geomID, rh.hit.primID, rh.ray.tfar, rh.hit.u, rh.hit.v);
  intersect_planes(ray, &hit);
  return hit;
}

bool EmbreeScene::occluded(const Ray& ray, RTCIntersectContextFlags flags) const {
  if (!is_valid(ray)) return false;
  Hit plane = miss(ray);
  if (intersect_planes(ray, &plane)) return true;
  RTCIntersectContext ctx = context(flags);
  RTCRay r = to_rtc(ray);
  rtcOccluded1(scene_, &ctx, &r);
  return r.tfar < 0.0f;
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
  RTCIntersectContext ctx = context(flags);
  rtcIntersect16(active, scene_, &ctx, &rh);
  for (int i = 0; i < 16; ++i) {
    if (!active[i]) continue;
    if (rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID)
      hits[i] = embree_hit(rh.hit.geomID[i], rh.hit.primID[i], rh.ray.tfar[i], rh.hit.u[i], rh.hit.v[i]);
    intersect_planes(rays[i], &hits[i]);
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
    if (intersect_planes(rays[i], &plane)) {
      occluded[i] = true;
      continue;
    }
    active[i] = -1;
    set_lane(r, i, rays[i]);
  }
  RTCIntersectContext ctx = context(flags);
  rtcOccluded16(active, scene_, &ctx, &r);
  for (int i = 0; i < 16; ++i)
    if (active[i]) occluded[i] = r.tfar[i] < 0.0f;
}

}  // namespace raytree
