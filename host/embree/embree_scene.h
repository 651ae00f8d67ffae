// embree_scene.h: a raytree Scene in Embree, set up as Embree's tutorials do, and the traversal that the kernels'
// stages run over on the host: EmbreeScene::geometry() hands them a SceneGeometry whose scene_intersect
// (kernels/bvh.h) is Embree's, as Cycles puts Embree under its scene_intersect.
// Triangles are an Embree triangle mesh; every other bounded primitive kind (RT_PRIM_KINDS: spheres, SDF objects) is a
// user geometry whose callbacks run the kernels' own per-primitive test, intersect_prim, so a new kind needs nothing
// here. Robust mode (no optimisation that gives up watertightness). Planes are tested beside it with the kernels'
// intersect_planes. Embree's own triangle test leaks for rays aimed exactly at a vertex even in robust mode (a known
// limitation: RenderKit/embree issues 174, 181, 387); with watertight_triangles, triangles are a user geometry too,
// inside Embree's BVH. SDF marches are counted as the kernels count them (kernels/sdf.h sdf_count), into the
// counters a query is given.
// These are the Embree path's queries: closest hit and occlusion, one ray at a time or in packets of 16,
// answering rays with NaN/inf components, zero directions or tmin > tmax as misses, like the kernels.
#pragma once

#include <embree3/rtcore.h>

#include "bvh/embree_device.h"
#include "kernels/bvh.h"
#include "scene/scene.h"

namespace raytree {

// An any-hit answer as a Hit (`raytree cast`, bench): prim 0 when something is hit, PRIM_NONE when not; t the ray's
// tmax.
inline Hit occlusion_hit(const Ray& r, bool occluded) { return Hit{r.dir.w, occluded ? 0u : PRIM_NONE, 0.0f, 0.0f}; }

class EmbreeScene {
 public:
  EmbreeScene(const EmbreeDevice& device, const Scene& scene, bool watertight_triangles = false);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;
  RTCScene get() const { return scene_; }

  double commit_ms() const { return commit_ms_; }  // the time rtcCommitScene took (the BVH build)

  // The scene as the kernels' stages read it (no BVH of raytree's own), traced by this scene wherever they call
  // scene_intersect; SDF marches are counted into sdf_counters (NUM_SDF_COUNTERS, kernels/types.h), or not if null.
  // It points into this scene and, through sdf_counters, into the caller's array.
  SceneGeometry geometry(uint* sdf_counters = nullptr) const;

  // The closest hit as the kernels report it (kernels/types.h: Hit), or with any_hit whether anything lies between
  // tmin and tmax (occlusion_hit). The flags tell Embree whether consecutive queries are coherent
  // (RTC_INTERSECT_CONTEXT_FLAG_COHERENT) or not (the default); sdf_counters as for geometry().
  Hit intersect(const Ray& ray, int any_hit, RTCIntersectContextFlags flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT,
                uint* sdf_counters = nullptr) const;

  // The same queries for a packet of 16 rays (rtcIntersect16 / rtcOccluded16) with the given context flags;
  // lanes with valid[i] == 0 are skipped and their outputs left as they were.
  void intersect_closest16(const int* valid, const Ray* rays, Hit* hits,
                           RTCIntersectContextFlags flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT) const;
  void occluded16(const int* valid, const Ray* rays, bool* occluded,
                  RTCIntersectContextFlags flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT) const;

  // What the callbacks of the user geometry of one primitive kind need: the scene, the kind, and whether the
  // primitives' bounds are widened (watertight triangles: Embree's box test may reject a ray that only touches a
  // box, which a ray aimed exactly at a vertex does).
  struct UserKind {
    const Scene* scene = nullptr;
    uint kind = 0;
    bool widened = false;
  };

 private:
  void attach_triangles(const EmbreeDevice& device);
  void attach_user_geometry(const EmbreeDevice& device, uint kind, size_t count, bool widened);
  // scene_intersect's answer over g (this scene's geometry, with a query's counters).
  Hit trace(const Ray& ray, int any_hit, RTCIntersectContextFlags flags, const SceneGeometry& g) const;
  static Hit traverse(const void* scene, const SceneGeometry* g, Ray ray, int any_hit);  // SceneGeometry.traversal

  const Scene& s_;
  SceneGeometry g_;  // host_geometry(s_): what intersect_prim and intersect_planes read
  RTCScene scene_ = nullptr;
  double commit_ms_ = 0.0;
  UserKind users_[NUM_PRIM_KINDS];
};

}  // namespace raytree
