// host_shading.h: the kernels' views of a scene held on the host (SceneGeometry without a BVH, ShadingData), so
// host code runs the kernels' own surface and shading functions on it: the Embree path and `raytree pick`.
#pragma once

#include <vector>

#include "kernels/surface.h"
#include "render/render.h"

namespace raytree {

// The scene's primitives as the kernels read them, one buffer per primitive kind (RT_PRIM_KINDS), with the BVH if
// given (without one, only the Embree traversal can trace; marches are not counted: sdf_counters is 0).
inline SceneGeometry host_geometry(const Scene& s, const Bvh* bvh = nullptr) {
  SceneGeometry g{};
#define HOST_GEOMETRY_KIND(KIND, name, Type, field, feature, bounded, what) g.field = s.field.data();
  RT_PRIM_KINDS(HOST_GEOMETRY_KIND)
#undef HOST_GEOMETRY_KIND
  g.num_planes = uint(s.planes.size());
  g.sdf_nodes = s.sdf_nodes.data();
  if (bvh) {
    g.nodes = bvh->nodes.data();
    g.num_nodes = uint(bvh->nodes.size());
    g.leaf_prims = bvh->leaf_prims.data();
    g.triangle_owners = bvh->triangle_owners.data();
  }
  return g;
}

// Points into `scene` and into its own members: neither copied nor moved, and `scene` must outlive it.
struct HostShading {
  HostShading(const Scene& scene, const RenderOptions& o)
      : lights(render_lights(scene, o)), tex(texture_buffers(scene)), g(host_geometry(scene)) {
    sd = ShadingData{scene.materials.data(), lights.data(), scene.triangle_attributes.data(), tex.info.data(),
                     tex.texels.data()};
  }
  HostShading(const HostShading&) = delete;
  HostShading& operator=(const HostShading&) = delete;

  std::vector<Light> lights;  // render_lights
  TextureBuffers tex;
  SceneGeometry g;
  ShadingData sd{};
};

}  // namespace raytree
