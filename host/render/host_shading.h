// host_shading.h: the kernels' views of a scene held on the host (SceneGeometry without a BVH, ShadingData), so
// host code runs the kernels' own surface and shading functions on it: the Embree path and `raytree pick`.
#pragma once

#include <vector>

#include "kernels/surface.h"
#include "render/render.h"

namespace raytree {

// The scene's primitives as the shading code reads them (no BVH: Embree traverses; marches are counted by
// EmbreeScene).
inline SceneGeometry host_geometry(const Scene& s) {
  SceneGeometry g{};
  g.triangles = s.triangles.data();
  g.spheres = s.spheres.data();
  g.planes = s.planes.data();
  g.num_planes = uint(s.planes.size());
  g.sdf_objects = s.sdf_objects.data();
  g.sdf_nodes = s.sdf_nodes.data();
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
