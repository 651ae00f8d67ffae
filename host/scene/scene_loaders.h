// scene_loaders.h: the loaders that fill a Scene. Each throws InputError naming the file, the place (JSON
// path or line) and what is wrong. Each reads positions in double and stores them in the working frame of the
// origin it is given (host/scene/floating_origin.h): world - origin, rounded once to float. Mesh appenders get that
// shift folded into their transform xf (world_to_frame(origin) * the mesh's own transform, in double).
#pragma once

#include <glm/glm.hpp>
#include <iosfwd>
#include <map>
#include <string>

#include "scene/scene.h"

namespace raytree {

// load_scene's one reading of a file, by extension, with positions stored relative to `origin` (Scene::origin).
Scene load_scene_in_frame(const std::string& path, const glm::dvec3& origin);

// Where loaders print warnings (std::cerr), muted while a MutedLoaderWarnings lives (load_scene's second reading of
// the same files).
std::ostream& loader_warnings();
struct MutedLoaderWarnings {
  MutedLoaderWarnings();
  ~MutedLoaderWarnings();
  MutedLoaderWarnings(const MutedLoaderWarnings&) = delete;
  MutedLoaderWarnings& operator=(const MutedLoaderWarnings&) = delete;

 private:
  bool was_;
};

// raytree's versioned JSON scene format (README.md, "Scene format").
Scene load_json_scene(const std::string& path, const glm::dvec3& origin = glm::dvec3(0.0));

// Eric Haines' Neutral File Format (NFF.TXT of the SPD); README.md, "NFF and PLY" says what maps to what.
Scene load_nff_scene(const std::string& path, const glm::dvec3& origin = glm::dvec3(0.0));

// A glTF 2.0 scene (.gltf or .glb; README.md, "glTF 2.0"): its meshes, materials, base colour textures, first
// perspective camera and KHR_lights_punctual lights. A file without a camera or lights gets the missing part
// from add_default_camera_and_light.
Scene load_gltf_scene(const std::string& path, const glm::dvec3& origin = glm::dvec3(0.0));

// How a mesh's own materials map onto scene materials.
struct MeshMaterials {
  int override_material = -1;              // if >= 0, every triangle gets this material
  std::map<std::string, int> by_mtl_name;  // MTL (or glTF) material name -> scene material, replacing the file's
};

// Appends a mesh file's triangles, by extension (.obj, .obj.gz, .ply, .ply.gz, .gltf, .glb); returns the (first) object
// index it used.
uint append_mesh_file(Scene& scene, const std::string& path, const glm::dmat4& xf, const MeshMaterials& mm);

// Appends the triangles of a Wavefront OBJ file (gzipped if the name ends in .gz), with its MTL materials,
// transformed by xf; returns the object index it used. MTL materials become scene materials named "FILE:NAME"
// (README.md, "Scene format"); a missing MTL file is a warning on stderr, its faces get the "default" material.
uint append_obj_mesh(Scene& scene, const std::string& path, const glm::dmat4& xf, const MeshMaterials& mm);

// Throws InputError naming the file (path) and the first bad line if OBJ text holds a line that is no OBJ statement
// (random bytes, control characters), a v/vn/vt line without its numbers or a face corner that is no vertex
// reference, or if it has no face at all (tinyobjloader would skip all of that and yield an empty mesh).
void check_obj_text(const std::string& text, const std::string& path);

// Appends the triangles of a PLY file (ascii, binary_little_endian or binary_big_endian; gzipped if the name ends
// in .gz) transformed by xf, with its vertex normals if it has nx ny nz; returns the object index it used. The
// triangles get mm.override_material if set, else the material named "default".
uint append_ply_mesh(Scene& scene, const std::string& path, const glm::dmat4& xf, const MeshMaterials& mm);

// Computes smooth vertex normals for the triangles [first, first + count) that have none (no attributes, or
// attributes with texture coordinates only, shaded flat): each vertex normal is the average of the normals of
// the faces around the vertex, weighted by each face's angle at the vertex, over the faces whose normal is within
// crease_angle_deg of the face being shaded. Vertices are identified by exact position. Those triangles get
// TriangleAttributes (texture coordinates kept, else 0) and SHADING_PHONG; degenerate triangles are left as they are.
void compute_vertex_normals(Scene& scene, size_t first_triangle, size_t count, float crease_angle_deg);

// How a JSON scene asks for a mesh to be shaded (README.md, "Scene format": "shading", "crease_angle").
// The default is smooth: Phong shading, with normals computed where the mesh has none.
struct MeshShading {
  uint mode = SHADING_PHONG;  // SHADING_FLAT, SHADING_GOURAUD or SHADING_PHONG
  float crease_angle_deg = 60.0f;
};

// Applies a MeshShading to the triangles [first, first + count): flat sets every triangle flat (attributes are kept
// but unused); otherwise normals are computed where missing (compute_vertex_normals) and every triangle that has
// vertex normals gets the mode.
void apply_mesh_shading(Scene& scene, size_t first_triangle, size_t count, const MeshShading& shading);

// Appends the meshes of a glTF 2.0 file's scene (node transforms, then xf), one object per node with a mesh, with
// its materials named "FILE:NAME" unless mm replaces them; cameras and lights are not read. Returns the object
// index of the first object added.
uint append_gltf_meshes(Scene& scene, const std::string& path, const glm::dmat4& xf, const MeshMaterials& mm);

}  // namespace raytree
