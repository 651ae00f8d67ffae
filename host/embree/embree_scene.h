// embree_scene.h: a raytree Scene in Embree, set up as Embree's tutorials do: triangles as an Embree
// triangle mesh, spheres as a user geometry that calls the kernels' own ray_sphere, in robust mode (no
// optimisation that gives up watertightness). Planes are tested beside it with the kernels' ray_plane.
// Embree's own triangle test leaks for rays aimed exactly at a vertex even in robust mode (a known
// limitation: RenderKit/embree issues 174, 181, 387); with watertight_triangles, triangles are instead a
// user geometry that calls the kernels' watertight ray_triangle, inside Embree's BVH. SDF objects are a user
// geometry that calls the kernels' sdf_march (kernels/sdf.h) and counts its marches as the kernels do.
// These are the Embree path's queries: closest hit and occlusion, one ray at a time or in packets of 16,
// answering rays with NaN/inf components, zero directions or tmin > tmax as misses, like the kernels.
#pragma once

#include <embree3/rtcore.h>
#include <atomic>
#include <memory>

#include "bvh/embree_device.h"
#include "kernels/sdf.h"
#include "scene/scene.h"

namespace raytree {

class EmbreeScene {
 public:
  EmbreeScene(const EmbreeDevice& device, const Scene& scene, bool watertight_triangles = false);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;
  RTCScene get() const { return scene_; }

  double commit_ms() const { return commit_ms_; }  // the time rtcCommitScene took (the BVH build)

  // The SDF user geometry's data: the scene's SDF arrays and the sphere-tracing counters (COUNTER_SDF_*).
  struct SdfUser {
    const SdfObject* objects = nullptr;
    const SdfNode* nodes = nullptr;
    std::atomic<unsigned long long> counters[NUM_SDF_COUNTERS] = {};
    void count(const SdfMarch& m);
  };
  // The sphere-tracing counters of every query so far, c[NUM_SDF_COUNTERS].
  void sdf_counters(unsigned long long* c) const;

  // The closest hit, as the kernels report it (kernels/types.h: Hit). The flags tell Embree whether
  // consecutive queries are coherent (RTC_INTERSECT_CONTEXT_FLAG_COHERENT) or not (the default).
  Hit intersect_closest(const Ray& ray, RTCIntersectContextFlags flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT) const;
  // Whether anything lies between tmin and tmax.
  bool occluded(const Ray& ray, RTCIntersectContextFlags flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT) const;

  // The same queries for a packet of 16 rays (rtcIntersect16 / rtcOccluded16) with the given context flags;
  // lanes with valid[i] == 0 are skipped and their outputs left as they were.
  void intersect_closest16(const int* valid, const Ray* rays, Hit* hits,
                           RTCIntersectContextFlags flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT) const;
  void occluded16(const int* valid, const Ray* rays, bool* occluded,
                  RTCIntersectContextFlags flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT) const;

 private:
  // A user geometry of `count` primitives with these callbacks, attached under geometry id `id`.
  void attach_user_geometry(const EmbreeDevice& device, size_t count, void* data, RTCBoundsFunction bounds,
                            RTCIntersectFunctionN intersect, RTCOccludedFunctionN occluded, unsigned id);
  void attach_triangles(const EmbreeDevice& device);
  void attach_watertight_triangles(const EmbreeDevice& device);
  void attach_spheres(const EmbreeDevice& device);
  void attach_sdfs(const EmbreeDevice& device);
  // Whether a plane lies in (tmin, tmax); the closest one into *hit (tmax shrinks to it).
  bool intersect_planes(const Ray& ray, Hit* hit) const;

  const Scene& s_;
  RTCScene scene_ = nullptr;
  double commit_ms_ = 0.0;
  std::unique_ptr<SdfUser> sdf_user_;
};

}  // namespace raytree
