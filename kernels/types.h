/* types.h: every type shared by the host (C++) and the kernels (OpenCL C). There is no second copy.
 *
 * All fields are 4-byte scalars or float4/uint4 (but PathState's two ushorts, which pair up into 4 bytes, and
 * BvhNode's arrays of 8 ushorts, 16 bytes each, and of 8 uchars), so the layout is the same under both compilers; the
 * host checks sizes and offsets with static_asserts below and tests/kernels/layout_test.cpp checks the device's view.
 * Elements refer to each other by uint index; PRIM_NONE / NO_INDEX mean "none". */
#ifndef RAYTREE_TYPES_H
#define RAYTREE_TYPES_H

#include "compat.h"

#define NO_INDEX 0xffffffffu

/* Scene features: the kernels are compiled with -DRT_FEATURES=<mask> holding only what a scene uses
 * (host/scene/scene_features.h derives it), so the code for everything else folds away; without the option (the generic
 * variant, and the host) every feature is on. FEATURE(f) is a compile-time constant.
 * One row per feature, in bit order: X(NAME, "name") makes FEATURE_NAME = 1u << its row, and "name" is what
 * `raytree info` and --stats print for the bit (host/scene/scene_features.cpp). */
/* clang-format off */
#define RT_FEATURE_LIST(X)                                                                                \
  X(TRIANGLES, "triangles")                                                                               \
  X(SPHERES, "spheres")                                                                                   \
  X(PLANES, "planes")                                                                                     \
  X(REFLECTION, "reflection")                     /* mirror reflection rays */                            \
  X(REFRACTION, "refraction")                     /* dielectrics: refraction, Fresnel, media */           \
  X(SURFACE_DETAIL, "surface-detail")             /* vertex normals (Phong, Gouraud), textures, checkers */ \
  X(SPOT_LIGHTS, "spot-lights")                                                                           \
  X(TRANSMISSIVE_SHADOWS, "transparent-shadows")                                                          \
  X(AREA_LIGHTS, "area-lights")                   /* sampled lights (RT_LIGHT_KINDS): area and line lights */ \
  X(SDF, "sdf")                                   /* ray-marched signed-distance (CSG) objects (kernels/sdf.h) */ \
  X(MICROFACET, "microfacet")                     /* Cook-Torrance materials and glossy rays (kernels/microfacet.h) */
/* clang-format on */
#define RT_FEATURE_BIT(NAME, name) FEATURE_BIT_##NAME,
RT_UINT_ENUM{RT_FEATURE_LIST(RT_FEATURE_BIT) NUM_FEATURES};
#define RT_FEATURE_MASK(NAME, name) FEATURE_##NAME = 1u << FEATURE_BIT_##NAME,
RT_UINT_ENUM{RT_FEATURE_LIST(RT_FEATURE_MASK) FEATURE_ALL = (1u << NUM_FEATURES) - 1u};
#ifndef RT_FEATURES
#define RT_FEATURES FEATURE_ALL
#endif
#define FEATURE(f) ((RT_FEATURES & (f)) != 0u)

/* The primitive kinds, one row each, in the order of their numbers (PRIM_KIND):
 *   X(KIND, name, Type, field, feature, bounded, what)
 * name: what `raytree pick` and the tests call it (prim_kind_name); Type: its struct below; field: the vector of
 * them in the host's Scene and the buffer of them in SceneGeometry (kernels/bvh.h); feature: the FEATURE_* bit of
 * scenes that have one; bounded: 1 for kinds in the BVH, 0 for kinds tested beside it (planes); what: how messages
 * name a list of them. Everything that goes by kind without knowing its geometry is made from this table: the
 * geometry buffers, their upload and binding, the owner and material of a hit, `raytree cast`'s primitive numbering
 * (kinds in this order), the feature bits of a scene, the BVH's and Embree's primitive lists (host/scene/kinds.h).
 * What a kind's geometry is stays written out: its intersection (bvh.h intersect_prim), its surface (surface.h
 * surface_point), its bounds (host/scene/kinds.h prim_bounds) and its loader. */
/* clang-format off */
#define RT_PRIM_KINDS(X)                                                           \
  X(TRIANGLE, triangle, Triangle, triangles, FEATURE_TRIANGLES, 1, "triangles")    \
  X(SPHERE, sphere, Sphere, spheres, FEATURE_SPHERES, 1, "spheres")                \
  X(PLANE, plane, Plane, planes, FEATURE_PLANES, 0, "planes")                      \
  X(SDF, sdf, SdfObject, sdf_objects, FEATURE_SDF, 1, "SDF objects") /* marched by kernels/sdf.h */
/* clang-format on */
#define RT_PRIM_ENUM(KIND, name, Type, field, feature, bounded, what) PRIM_##KIND,
RT_UINT_ENUM{RT_PRIM_KINDS(RT_PRIM_ENUM) NUM_PRIM_KINDS};

/* A primitive reference packs the primitive kind in the top bits and its index below. */
#define PRIM_KIND_SHIFT 28
#define PRIM_INDEX_MASK 0x0fffffffu
#define PRIM_NONE 0xffffffffu

INLINE uint prim_ref(uint kind, uint index) { return kind << PRIM_KIND_SHIFT | index; }
INLINE uint prim_kind(uint ref) { return ref >> PRIM_KIND_SHIFT; }
INLINE uint prim_index(uint ref) { return ref & PRIM_INDEX_MASK; }

/* A ray: origin and tmin, direction and tmax. Directions need not be normalised; t is in units of dir. */
typedef struct Ray {
  float4 org; /* xyz origin, w tmin */
  float4 dir; /* xyz direction, w tmax */
} Ray;

/* A ray with tmax < 0 is dead: a queue slot (child, shadow ray) that holds no ray to trace (ray_tree.h kill_ray). */
INLINE int ray_is_dead(Ray r) { return r.dir.w < 0.0f; }

/* The closest hit of a ray: prim == PRIM_NONE for a miss, else the primitive as the geometry names it (on the device a
 * triangle's or sphere's leaf copy; bvh.h: hit_ref gives its reference). (u, v) are the primitive's own parameters. */
typedef struct Hit {
  float t;
  uint prim;
  float u, v;
} Hit;

#define RAY_CAMERA 0u
#define RAY_REFLECTION 1u
#define RAY_REFRACTION 2u
#define MEDIUM_STACK_SIZE 4

/* What a ray of the ray tree carries besides its geometry: the weight of its contribution to its pixel,
 * its depth, its kind, its ray cone (kernels/cone.h) and the camera sample it descends from. `sample` holds the camera
 * sample in its low bits (PATH_CAMERA_SAMPLE, spp <= 256); a path that has split into glossy rays (ray_tree.h) also
 * sets PATH_BRANCHED and a key of its branch in PATH_BRANCH_KEY, so each glossy ray draws numbers of its own. The
 * rays through an image point (adaptive supersampling) set POINT_SAMPLE instead, and hold their slot in its pass in
 * the bits below it (accumulate.h: path_frame_slot); their `pixel` is then the point's random-number key (camera.h:
 * camera_point_path), which takes the branch's key when they split (ray_tree.h: make_glossy_child). */
#define PATH_CAMERA_SAMPLE 0xffu
#define PATH_BRANCH_KEY 0x3fffff00u
#define POINT_SAMPLE 0x40000000u
#define PATH_BRANCHED 0x80000000u
typedef struct PathState {
  float4 weight;    /* rgb throughput; w the ray cone's spread angle (radians; the width grows by it per unit length) */
  uint pixel;       /* the pixel's index in the whole image, y * width + x (accumulate.h: path_frame_slot) */
  ushort depth;     /* 0 for camera rays; children of a depth-d ray have depth d + 1 */
  ushort kind;      /* RAY_CAMERA, RAY_REFLECTION or RAY_REFRACTION */
  float cone_width; /* the ray cone's width at the ray's origin (world units) */
  uint sample;      /* the camera sample of its pixel it descends from (the random-number key, kernels/random.h) */
} PathState;

/* The dielectrics a ray is inside (material indices, innermost last; see ray_tree.h) and the surfaces it has
 * crossed without interaction (nested dielectrics) since its last real hit. Only kernel variants with
 * FEATURE_REFRACTION keep it: in a queue of its own beside the path states, so other scenes' rays are lean. */
typedef struct MediumStack {
  uint media[MEDIUM_STACK_SIZE];
  uint count; /* entries used in media[] */
  uint passes;
} MediumStack;

/* Ray counters kept by the stages (the --stats figures). */
#define COUNTER_SHADOW 0
#define COUNTER_REFLECTION 1
#define COUNTER_REFRACTION 2
#define COUNTER_CUT_BY_WEIGHT 3  /* child rays not traced: weight below the cutoff */
#define COUNTER_CUT_BY_DEPTH 4   /* child rays not traced: beyond the depth limit */
#define COUNTER_TOTAL_INTERNAL 5 /* refractions turned into reflections */
#define COUNTER_DEPTH_BASE 8     /* + d: rays of depth d shaded (d <= MAX_TREE_DEPTH) */
#define MAX_TREE_DEPTH 64
#define COUNTER_LIGHT_BASE (COUNTER_DEPTH_BASE + MAX_TREE_DEPTH + 1) /* + j: live shadow rays toward light j */
#define MAX_COUNTED_LIGHTS 32                                        /* lights from the last one on share its counter */
#define NUM_COUNTERS (COUNTER_LIGHT_BASE + MAX_COUNTED_LIGHTS)

/* Sphere-tracing counters, kept by intersection (SceneGeometry.sdf_counters, a buffer of the geometry): every
 * march of a ray through an SDF object's bounds, its steps in all, the most steps of one march (atomic_max),
 * and the marches that hit the step cap (SDF_MAX_STEPS, a defined miss). */
#define COUNTER_SDF_MARCHES 0
#define COUNTER_SDF_STEPS 1
#define COUNTER_SDF_MAX_STEPS 2
#define COUNTER_SDF_CAPPED 3
#define NUM_SDF_COUNTERS 4

/* Where the device keeps a counter set (the ray counters, the SDF counters): COUNTER_COPIES copies, COUNTER_STRIDE
 * uints (NUM_COUNTERS, the larger set, rounded up to 64 bytes) apart, and each work-group counts into copy (group id
 * mod COUNTER_COPIES) (kernels/compat.h: COUNT), so that the work-groups running at once rarely contend for one cache
 * line; the host sums the copies (host/opencl/device_scene.h: read_counter_copies). The host's own stages count into
 * one set. */
#define COUNTER_COPIES 64
#define COUNTER_STRIDE ((NUM_COUNTERS + 15) / 16 * 16)

/* A shadow ray toward one light, and the radiance it adds to its pixel if nothing blocks it. A shadow ray
 * with ray.dir.w (tmax) < 0 is dead: the light cannot contribute, and intersect_shadow skips it.
 * intersect_shadow scales radiance by what reaches the light (0 when blocked). */
typedef struct ShadowRay {
  Ray ray;
  float4 radiance; /* rgb, already multiplied by the path weight; w unused */
} ShadowRay;

/* A node of the 8-wide BVH (layout "Bvh"): the boxes of its BVH_WIDTH children side by side (element c of each
 * array is child c, so one float8 operation tests a ray against all of them), and one byte per child naming it.
 * Children fill the slots from 0. A node's inner children lie side by side in `nodes` from first_node, and the
 * primitives of its leaf children side by side in `leaf_prims` from first_prim, so a child's byte holds only an
 * offset (BVH_CHILD_*; bvh.h: bvh_child gives the child's reference: an inner node's index, or a leaf,
 * BVH_LEAF | (count - 1) << BVH_COUNT_SHIFT | first, naming leaf_prims[first .. first + count) (LeafPrim)), as the
 * compressed wide BVH of Ylitie et al. 2017 does. Eight lanes, not four: on the dragon the tree has 10 levels
 * instead of 15, and one ray's traversal on PoCL is 5-29% faster (bench/TRAVERSAL.md, round three).
 * The boxes are quantized, as in Ylitie et al. 2017 ("Efficient incoherent ray traversal on GPUs through compressed
 * wide BVHs") but to 16 bits: on axis a, a plane q (lo_x[c] ...) lies at origin[a] + q * 2^(exponent a - 127), the
 * exponent being byte a of `exponents` (bvh.h: bvh_plane). The step is a power of two, so the product is exact and
 * every device, fused or not, gets the same float. The host rounds each plane outward and checks it with the same
 * float operations (bvh_build.cpp), so a child's quantized box holds its exact one. 128 bytes, two 64-byte lines,
 * instead of 224 with float planes and 32-bit references; 8-bit planes made Sponza's shadow rays 2.6-3.5 times
 * slower on PoCL, their boxes up to 1/255 of the parent's extent too large (bench/TRAVERSAL.md, round five). */
#define BVH_WIDTH 8
typedef struct BvhNode {
  float origin[3];
  uint exponents; /* biased exponents of the steps: byte 0 x, 1 y, 2 z */
  ushort lo_x[BVH_WIDTH], lo_y[BVH_WIDTH], lo_z[BVH_WIDTH];
  ushort hi_x[BVH_WIDTH], hi_y[BVH_WIDTH], hi_z[BVH_WIDTH];
  uint first_node;        /* the inner children: nodes[first_node + k], k < BVH_WIDTH */
  uint first_prim;        /* the leaf children's primitives: leaf_prims[first_prim + offset ...] */
  uchar child[BVH_WIDTH]; /* BVH_CHILD_NONE, BVH_CHILD_NODE | k, or BVH_CHILD_LEAF | count - 1, offset */
} BvhNode;

#define BVH_CHILD_NONE 0x00u     /* an empty slot: its box is never tested */
#define BVH_CHILD_NODE 0x20u     /* | k: nodes[first_node + k] */
#define BVH_CHILD_LEAF 0x80u     /* | (count - 1) << BVH_CHILD_COUNT_SHIFT | offset: leaf_prims[first_prim + offset] */
#define BVH_CHILD_NODE_MASK 7u   /* k: 3 bits */
#define BVH_CHILD_COUNT_SHIFT 5u /* count - 1 (2 bits): (b >> BVH_CHILD_COUNT_SHIFT) & BVH_CHILD_COUNT_MASK */
#define BVH_CHILD_COUNT_MASK 3u
#define BVH_CHILD_OFFSET_MASK 31u /* offset: 5 bits */

#define BVH_LEAF 0x80000000u
#define BVH_COUNT_SHIFT 28
#define BVH_MAX_LEAF 4u /* prims per leaf: count - 1 fits the child byte's 2 bits, and 8 leaves' offsets its 5 */
#define BVH_FIRST_MASK 0x0fffffffu

#define SHADING_FLAT 0u    /* the face normal */
#define SHADING_GOURAUD 1u /* the local model at the vertices, intensities interpolated */
#define SHADING_PHONG 2u   /* vertex normals interpolated, the local model at the hit */

typedef struct Triangle {
  float4 v0, v1, v2; /* w unused */
  uint material;
  uint object;
  uint shading;    /* SHADING_*; flat unless the triangle has attributes */
  uint attributes; /* index into the TriangleAttributes buffer, or NO_INDEX */
} Triangle;

/* Per-vertex data of a triangle that has it: unit vertex normals and texture coordinates. */
typedef struct TriangleAttributes {
  float4 n0, n1, n2; /* xyz unit normals; w unused */
  float4 uv01;       /* u0 v0 u1 v1 */
  float4 uv2;        /* u2 v2; zw unused */
} TriangleAttributes;

typedef struct Sphere {
  float4 center_radius; /* xyz centre, w radius */
  uint material;
  uint object;
  uint pad0, pad1;
} Sphere;

/* What a triangle's shading reads besides its vertices and attributes; triangles that share all three share one
 * (SceneGeometry.triangle_owners), so a leaf's copy names it in one word (LeafTriangle). */
typedef struct TriangleOwner {
  uint material;
  uint object;
  uint shading; /* SHADING_* */
  uint pad0;
} TriangleOwner;

/* A triangle as a leaf holds it (LeafPrim): its vertices, with the bits of three words in their w lanes: v0.w its
 * owner (an index into triangle_owners), v1.w its attributes (Triangle.attributes), v2.w its reference. 48 bytes
 * where the scene's Triangle has 64: the traversal reads the vertices and the reference, shading the rest (bvh.h:
 * triangle_at gives the whole Triangle back). */
typedef struct LeafTriangle {
  float4 v0, v1, v2;
} LeafTriangle;

/* A leaf's primitive as traversal reads it, in leaf order (a Bvh leaf names a range of them): a triangle or a sphere
 * copied out of the scene, so that a leaf's primitives lie side by side in memory instead of wherever the scene put
 * them (the dragon's traversal waited on those scattered loads), and in triangle.v2.w (beyond a sphere's 32 bytes)
 * the bits of the primitive's reference (prim_ref, any kind; the rest is unused for other kinds).
 * On the device these copies are the only triangles and spheres: a hit names the copy it hit, and shading reads it
 * there (bvh.h: hit_ref, triangle_at, sphere_at), so no table leads from a scene index to its copy. */
typedef union LeafPrim {
  LeafTriangle triangle;
  Sphere sphere;
} LeafPrim;

INLINE uint leaf_prim_ref(GLOBAL const LeafPrim* p) { return as_uint(p->triangle.v2.w); }
/* The kinds a LeafPrim holds itself (the union's members); any other kind is its reference alone. */
INLINE int leaf_holds_kind(uint kind) { return kind == PRIM_TRIANGLE || kind == PRIM_SPHERE; }

/* An infinite plane {p : dot(normal, p) == d}; tested beside the BVH, which holds only bounded primitives. */
typedef struct Plane {
  float4 normal_d; /* xyz unit normal, w d */
  uint material;
  uint object;
  uint pad0, pad1;
} Plane;

/* SDF expression nodes (SdfNode.op): primitives in their own frame, then the operations on two operands. */
#define SDF_SPHERE 0u      /* params.x radius */
#define SDF_BOX 1u         /* params.xyz half extents */
#define SDF_ROUNDED_BOX 2u /* params.xyz half extents (outer), w edge radius */
#define SDF_TORUS 3u       /* around the y axis: params.x major radius, y minor radius */
#define SDF_CYLINDER 4u    /* capped, along y: params.x radius, y half height */
#define SDF_CAPSULE 5u     /* the segment y in [-h, h] swept by a sphere: params.x radius, y h */
#define SDF_PLANE 6u       /* the half-space dot(params.xyz, p) <= params.w (unit normal) */
#define SDF_UNION 8u
#define SDF_INTERSECTION 9u
#define SDF_DIFFERENCE 10u   /* a minus b */
#define SDF_SMOOTH_UNION 11u /* polynomial smooth minimum with blend radius k */
#define SDF_STACK_SIZE 16    /* the evaluator's operand stack; the host refuses trees that need more */
#define SDF_MAX_NODES 64     /* nodes of one object's tree */

/* One node of an SDF object's expression tree, in postfix order (operands before their operation). A
 * primitive carries its whole transform, composed on the host from every node above it: its frame point is
 * (dot(row0.xyz, p) + row0.w, dot(row1.xyz, p) + row1.w, dot(row2.xyz, p) + row2.w) for the world point p,
 * and its distance times `scale` is a world distance. Operations combine world distances. */
typedef struct SdfNode {
  float4 row0, row1, row2; /* primitives: world to primitive frame (rotation and 1 / scale, then translation) */
  float4 params;           /* primitives: sizes, see SDF_* */
  uint op;                 /* SDF_* */
  float scale;             /* primitives: the frame's uniform scale */
  float k;                 /* SDF_SMOOTH_UNION: blend radius, world units */
  uint pad;
} SdfNode;

/* An SDF object: nodes[first .. first + count), its conservative world bounds, and how it is marched. */
typedef struct SdfObject {
  float4 lo; /* xyz bounds; w: eps0, the hit epsilon near the ray origin (world units) */
  float4 hi; /* xyz bounds; w: 1 / lipschitz, the share of the distance that is a safe step */
  uint first, count;
  uint material;
  uint object;
} SdfObject;

/* A texture in the texel buffer: texels[offset + y * width + x], linear rgb, row 0 at the top; then its mip levels,
 * each max(1, w / 2) x max(1, h / 2) of the one before, down to 1 x 1 (levels in all, the image included). */
typedef struct TextureInfo {
  uint offset, width, height, levels;
} TextureInfo;

#define SPECULAR_PHONG 0u    /* (r.v)^n */
#define SPECULAR_BLINN 1u    /* (h.n)^n */
#define HIGHLIGHT_PLASTIC 0u /* the highlight takes the light's colour */
#define HIGHLIGHT_METAL 1u   /* the highlight takes the object's colour */
#define PATTERN_NONE 0u
#define PATTERN_CHECKER 1u    /* 3-D checker of cells pattern_scale wide: color and color2 alternate */
#define FRESNEL_NONE 0u       /* constant kr and kt, as in Whitted 1980 */
#define FRESNEL_SCHLICK 1u    /* Schlick's approximation */
#define FRESNEL_DIELECTRIC 2u /* the exact unpolarised dielectric equations */

/* The checker's phase (color.w, color2.w, emission.w) is the scene's working origin in cells, modulo 2
 * (host/scene/floating_origin.h: set_checker_phases), so its cells stay where they are in world coordinates; 0 for a
 * scene at the origin. Mirror reflection kr and transmission kt weight the reflected and refracted rays. With
 * FRESNEL_NONE they are used as given; otherwise the Fresnel reflectance F at the hit scales them: kr F and kt (1 - F).
 * Inside a dielectric, light is absorbed by exp(-absorption * distance) per channel (Beer-Lambert). Where dielectrics
 * overlap, the one with the higher priority is the medium (nested dielectrics, Schmidt & Budge 2002). */
typedef struct Material {
  float4 color;      /* Od, rgb; w: the checker's phase in x (below) */
  float4 color2;     /* the checker's second colour; w: its phase in y */
  float4 emission;   /* ke, rgb radiance the surface emits toward the viewer; w: the checker's phase in z */
  float4 kr;         /* mirror reflection weight, rgb */
  float4 kt;         /* transmission weight, rgb */
  float4 absorption; /* per unit length inside the medium, rgb */
  float ka, kd, ks, shininess;
  uint specular_model;
  uint highlight;
  uint pattern;
  float pattern_scale;
  float ior;
  uint fresnel;
  uint priority;
  uint texture; /* index of the diffuse-colour texture, or NO_INDEX */
  /* The Cook-Torrance model (kernels/microfacet.h), for model == MODEL_COOK_TORRANCE: color is the base colour (times
   * texture), ior and absorption as above; kd, ks, shininess, specular_model, highlight, kr and fresnel are unused. */
  uint model;          /* MODEL_WHITTED (Phong or Blinn, the fields above) or MODEL_COOK_TORRANCE */
  float roughness;     /* perceptual roughness in [0, 1]: alpha = roughness^2 */
  float metallic;      /* in [0, 1] */
  float specular;      /* the dielectric's Fresnel factor (KHR_materials_specular): F0 = specular ((ior-1)/(ior+1))^2 */
  float transmission;  /* in [0, 1]: the share of the dielectric base transmitted (kt is set with it) */
  uint glossy_samples; /* glossy rays per lobe at a rough hit; 0: the scene's (SceneConstants.glossy_samples) */
  uint thin;           /* 1: thin-walled transmission (glTF without KHR_materials_volume): straight through */
  uint pbr_texture;    /* metallic-roughness texture (G scales roughness, B metallic), or NO_INDEX */
  uint normal_texture; /* tangent-space normal map, or NO_INDEX */
  float normal_scale;  /* scales the normal map's x and y */
  uint alpha_mode;     /* ALPHA_OPAQUE, ALPHA_MASK or ALPHA_BLEND */
  float alpha_cutoff;  /* ALPHA_MASK: coverage below it is a hole */
  float alpha;         /* coverage factor (times alpha_texture's texel w) */
  uint alpha_texture;  /* whose texels' w is the coverage, or NO_INDEX */
  uint pad0, pad1;
} Material;

#define MODEL_WHITTED 0u
#define MODEL_COOK_TORRANCE 1u
#define ALPHA_OPAQUE 0u
#define ALPHA_MASK 1u  /* cut-outs: an alpha test inside traversal */
#define ALPHA_BLEND 2u /* see-through without bending: the rest of the light goes straight on */

/* The light kinds, one row each, in the order of their numbers (LIGHT_KIND):
 *   X(KIND, name, sampling, samples, feature_name, feature)
 * name: the scene format's and --stats' word for it (light_type_name); sampling: LIGHT_SAMPLES_ONE (one shadow ray,
 * toward its position), LIGHT_SAMPLES_GRID (area lights: a stratified n x n grid over the light) or
 * LIGHT_SAMPLES_SEGMENT (line lights: strata along the segment); samples: the shadow rays a sampled light casts unless
 * the scene or --light-samples asks for others (light_sample_count); feature_name: what `raytree info` calls scenes
 * with one; feature: the FEATURE_* bit its shading needs (every sampled light needs FEATURE_AREA_LIGHTS), 0 for none.
 * The sampled-light rule (shade.h is_sampled_light), the shadow rays a light casts, the light names and the light
 * features of a scene are made from it; how a kind emits (its points, direction and incidence) is shade.h's. */
/* clang-format off */
#define RT_LIGHT_KINDS(X)                                                      \
  X(POINT, point, ONE, 1, "point-lights", 0)                                   \
  X(DIRECTIONAL, directional, ONE, 1, "directional-lights", 0)                 \
  X(SPOT, spot, ONE, 1, "spot-lights", FEATURE_SPOT_LIGHTS)                    \
  X(QUAD, quad, GRID, 16, "area-lights", FEATURE_AREA_LIGHTS)                  \
  X(TRIANGLE, triangle, GRID, 16, "area-lights", FEATURE_AREA_LIGHTS)          \
  X(DISC, disc, GRID, 16, "area-lights", FEATURE_AREA_LIGHTS)                  \
  X(LINE, line, SEGMENT, 8, "line-lights", FEATURE_AREA_LIGHTS)
/* clang-format on */
#define LIGHT_SAMPLES_ONE 0u
#define LIGHT_SAMPLES_GRID 1u
#define LIGHT_SAMPLES_SEGMENT 2u
#define RT_LIGHT_ENUM(KIND, name, sampling, samples, feature_name, feature) LIGHT_##KIND,
RT_UINT_ENUM{RT_LIGHT_KINDS(RT_LIGHT_ENUM) NUM_LIGHT_KINDS};
/* Bit t set for the light kinds t cast more than one shadow ray (LIGHT_SAMPLED_KINDS) and for the area lights, sampled
 * on a grid (LIGHT_AREA_KINDS). */
#define RT_LIGHT_SAMPLED_BIT(KIND, name, sampling, samples, feature_name, feature) \
  | (LIGHT_SAMPLES_##sampling != LIGHT_SAMPLES_ONE ? 1u << LIGHT_##KIND : 0u)
#define RT_LIGHT_AREA_BIT(KIND, name, sampling, samples, feature_name, feature) \
  | (LIGHT_SAMPLES_##sampling == LIGHT_SAMPLES_GRID ? 1u << LIGHT_##KIND : 0u)
RT_UINT_ENUM{LIGHT_SAMPLED_KINDS = 0u RT_LIGHT_KINDS(RT_LIGHT_SAMPLED_BIT),
             LIGHT_AREA_KINDS = 0u RT_LIGHT_KINDS(RT_LIGHT_AREA_BIT)};

/* Where a light is: point and spot lights at position; a quad has a corner at position and edges edge1 and edge2; a
 * triangle the corners position, position + edge1 and position + edge2; a disc its centre at position, its unit normal
 * in direction and radius-long orthogonal axes edge1 and edge2 in its plane; a line light is the segment from
 * position to position + edge1. Quads and triangles emit toward cross(edge1, edge2), discs toward direction.
 * Attenuation is 1 / (kc + kl d + kq d^2) for point, spot and line lights; directional lights have none.
 * Area lights (quad, triangle, disc) emit radiance `intensity` from their front side, with no attenuation
 * but the form factor (kernels/shade.h). Sampled lights (area and line lights) cast `samples` shadow rays
 * (a square number for area lights); the others cast one. A spot light scales by clamp((cos a - cos_outer) / (cos_inner
 * - cos_outer), 0, 1)^falloff, where a is the angle between its axis and the direction to the point. */
typedef struct Light {
  float4 position;  /* point, spot */
  float4 direction; /* unit; the direction the light travels (directional, spot axis) */
  float4 intensity; /* Ip, rgb */
  float kc, kl, kq;
  uint type;
  float cos_inner, cos_outer, falloff;
  uint samples; /* shadow rays per shaded point: 1 but for area and line lights */
  float4 edge1; /* quad, triangle, disc, line: see above; w unused */
  float4 edge2;
} Light;

/* A pinhole camera: the ray through the continuous image point (x, y), with (0, 0) the top-left corner and
 * y growing down, has direction corner + x * du + y * dv. */
typedef struct Camera {
  float4 origin;
  float4 corner;
  float4 du;
  float4 dv;
  uint width, height;
  uint spp;         /* camera samples per pixel: a square n x n; 0 means 1 */
  uint sampling;    /* SAMPLING_REGULAR or SAMPLING_JITTERED */
  float cone;       /* ray cones (kernels/cone.h): 1 gives each sample the cone of its share of the pixel; 0 none */
  uint sample_pass; /* 0: every sample of the grid; s + 1: only sample s of it (a progressive pass, camera.h) */
  uint pad1, pad2;
} Camera;

/* The pixels a render's frame holds: [x0, x0 + width) x [y0, y0 + height) of the camera's image, which is image_width
 * wide. A render of part of an image (host/render/region.h) keeps every path's pixel index in the whole image, so its
 * random numbers are those of the whole render; only the frame slot it writes is counted in the window. */
typedef struct FrameWindow {
  uint x0, y0, width, height;
  uint image_width;
  uint pad0, pad1, pad2;
} FrameWindow;

#define SAMPLING_REGULAR 0u  /* the centres of an n x n grid of cells over the pixel */
#define SAMPLING_JITTERED 1u /* one uniformly random point in each cell of that grid (stratified) */

/* The pixel reconstruction filter (kernels/filter.h): a pixel is the weighted mean of the camera samples within
 * `radius` pixels of its centre in x and in y, each weighing f(dx) f(dy). Box: f = 1; tent: f = radius - |d|;
 * Gaussian: f = exp(-alpha d^2) - exp(-alpha radius^2), alpha = 1 / (2 sigma^2). */
typedef struct Filter {
  uint type; /* FILTER_BOX, FILTER_TENT or FILTER_GAUSSIAN */
  float radius;
  float alpha; /* Gaussian only */
  uint pad;
} Filter;

#define FILTER_BOX 0u
#define FILTER_TENT 1u
#define FILTER_GAUSSIAN 2u

/* The primary hit of one camera ray (the G-buffer, or AOVs, of `raytree render --aov`; kernels/gbuffer.h writes
 * it). A miss has depth +inf, position, normal and albedo 0, and object = material = prim = NO_INDEX. */
typedef struct GBufferSample {
  float4 position; /* xyz the hit point, w the depth: the distance along the camera ray */
  float4 normal;   /* xyz the unit shading normal, turned toward the camera; w unused */
  float4 albedo;   /* rgb the object colour Od at the hit (texture, checker or plain colour); w unused */
  uint object;     /* index into the scene's objects */
  uint material;
  uint prim; /* the primitive reference (kind and index, as Hit::prim) */
  uint pad;
} GBufferSample;

/* Scene-wide constants every shading stage needs. */
typedef struct SceneConstants {
  float4 background; /* rgb radiance of rays that miss */
  float4 ambient;    /* Ia, rgb */
  uint num_lights;
  uint num_planes;
  uint num_triangles;
  uint num_spheres;
  uint max_depth;            /* the deepest ray of the tree (camera rays are depth 0) */
  float min_weight;          /* child rays with a smaller largest weight component are not traced */
  uint transmissive_shadows; /* 1: shadow rays pass transparent surfaces, scaled by their kt */
  uint shadow_slots;         /* shadow rays per queue item: the sum of the lights' samples */
  uint child_slots;          /* child rays per queue item: 2, or 2 N for glossy rays (ray_tree.h) */
  uint glossy_samples;       /* N of materials that give none (or of all, when glossy_override) */
  uint glossy_override;      /* 1: --glossy-samples overrides every material's own N */
  uint pad0;
} SceneConstants;

/* The layout checked on both sides: sizes, and the offsets of fields that follow float4s. The host checks it
 * with static_asserts (below); kernels/layout_probe.cl reports the device's view to tests/kernels/layout_test.cpp. */
/* clang-format off */
#define RT_LAYOUT_LIST(SIZE, OFFSET)                                                                        \
  SIZE(Ray) SIZE(Hit) SIZE(PathState) SIZE(MediumStack) SIZE(ShadowRay) SIZE(BvhNode) SIZE(Triangle)       \
  SIZE(TriangleAttributes) SIZE(Sphere) SIZE(LeafPrim) SIZE(Plane) SIZE(Material) SIZE(Light) SIZE(Camera) SIZE(Filter)    \
  SIZE(FrameWindow) SIZE(LeafTriangle) SIZE(TriangleOwner)                                                 \
  SIZE(SceneConstants) SIZE(SdfNode) SIZE(SdfObject) SIZE(GBufferSample)                                    \
  OFFSET(Ray, dir)                                                                                          \
  OFFSET(Hit, prim)                                                                                         \
  OFFSET(PathState, pixel) OFFSET(PathState, kind) OFFSET(PathState, cone_width) OFFSET(PathState, sample)  \
  OFFSET(MediumStack, count) OFFSET(MediumStack, passes)                                                    \
  OFFSET(ShadowRay, radiance)                                                                               \
  OFFSET(BvhNode, lo_x) OFFSET(BvhNode, hi_x) OFFSET(BvhNode, first_node) OFFSET(BvhNode, child)           \
  OFFSET(Triangle, material) OFFSET(Triangle, attributes)                                                   \
  OFFSET(TriangleAttributes, uv2)                                                                           \
  OFFSET(Sphere, material)                                                                                  \
  OFFSET(Plane, material)                                                                                   \
  OFFSET(Material, emission) OFFSET(Material, ka) OFFSET(Material, pattern_scale) OFFSET(Material, texture) \
  OFFSET(Material, kt) OFFSET(Material, model) OFFSET(Material, glossy_samples) OFFSET(Material, normal_scale) \
  OFFSET(Material, alpha_texture)                                                                           \
  OFFSET(Light, intensity) OFFSET(Light, kc) OFFSET(Light, cos_inner) OFFSET(Light, samples)                \
  OFFSET(Light, edge2)                                                                                      \
  OFFSET(Camera, spp) OFFSET(Camera, dv) OFFSET(Camera, width) OFFSET(Camera, cone)                         \
  OFFSET(Filter, alpha)                                                                                     \
  OFFSET(SceneConstants, shadow_slots) OFFSET(SceneConstants, num_lights)                                   \
  OFFSET(SceneConstants, transmissive_shadows) OFFSET(SceneConstants, child_slots)                          \
  OFFSET(SdfNode, params) OFFSET(SdfNode, op) OFFSET(SdfNode, k)                                            \
  OFFSET(SdfObject, hi) OFFSET(SdfObject, first) OFFSET(SdfObject, object)                                  \
  OFFSET(GBufferSample, albedo) OFFSET(GBufferSample, object) OFFSET(GBufferSample, prim)
/* clang-format on */

#ifndef __OPENCL_C_VERSION__
/* The material every loader starts from (the defaults of the JSON format): white, ka 0.1, kd 0.9, no specular, no
 * reflection or transmission, ior 1.5. A new Material field with a default other than 0 gets it here, in the same file
 * as the field. Host only: the kernels read materials, they never make one. */
inline Material default_material() {
  Material m{};
  m.color = make_float4(1.0f, 1.0f, 1.0f, 0.0f);
  m.color2 = make_float4(0.0f, 0.0f, 0.0f, 0.0f);
  m.ka = 0.1f;
  m.kd = 0.9f;
  m.ks = 0.0f;
  m.shininess = 32.0f;
  m.specular_model = SPECULAR_PHONG;
  m.highlight = HIGHLIGHT_PLASTIC;
  m.pattern = PATTERN_NONE;
  m.pattern_scale = 1.0f;
  m.ior = 1.5f;
  m.fresnel = FRESNEL_NONE;
  m.priority = 0;
  m.texture = NO_INDEX;
  m.model = MODEL_WHITTED;
  m.roughness = 1.0f;
  m.specular = 1.0f;
  m.pbr_texture = NO_INDEX;
  m.normal_texture = NO_INDEX;
  m.normal_scale = 1.0f;
  m.alpha_mode = ALPHA_OPAQUE;
  m.alpha_cutoff = 0.5f;
  m.alpha = 1.0f;
  m.alpha_texture = NO_INDEX;
  return m;
}

#include <cstddef>
static_assert(NUM_PRIM_KINDS < 15u, "a primitive kind must fit PRIM_KIND_SHIFT's bits and differ from PRIM_NONE's");
static_assert(NUM_LIGHT_KINDS <= 32u && NUM_FEATURES <= 32u, "the light-kind and feature masks are 32-bit");
#define RT_CHECK_LAYOUT(T, size) static_assert(sizeof(T) == (size) && alignof(T) <= 16, #T " layout")
RT_CHECK_LAYOUT(Ray, 32);
RT_CHECK_LAYOUT(Hit, 16);
RT_CHECK_LAYOUT(PathState, 32);
RT_CHECK_LAYOUT(MediumStack, 24);
RT_CHECK_LAYOUT(ShadowRay, 48);
RT_CHECK_LAYOUT(BvhNode, 16 + 12 * BVH_WIDTH + 8 + BVH_WIDTH);
static_assert(offsetof(BvhNode, lo_x) == 16 && offsetof(BvhNode, hi_x) == 16 + 6 * BVH_WIDTH &&
                  offsetof(BvhNode, first_node) == 16 + 12 * BVH_WIDTH &&
                  offsetof(BvhNode, child) == 24 + 12 * BVH_WIDTH,
              "BvhNode fields");
static_assert(BVH_WIDTH - 1 <= BVH_CHILD_NODE_MASK && BVH_MAX_LEAF - 1 <= BVH_CHILD_COUNT_MASK &&
                  BVH_CHILD_COUNT_MASK << BVH_CHILD_COUNT_SHIFT < BVH_CHILD_LEAF &&
                  (BVH_WIDTH - 1) * BVH_MAX_LEAF <= BVH_CHILD_OFFSET_MASK,
              "a child byte holds an inner child's k, and a leaf's count and offset");
RT_CHECK_LAYOUT(Triangle, 64);
RT_CHECK_LAYOUT(Sphere, 32);
RT_CHECK_LAYOUT(LeafTriangle, 48);
RT_CHECK_LAYOUT(TriangleOwner, 16);
RT_CHECK_LAYOUT(LeafPrim, 48);
RT_CHECK_LAYOUT(Plane, 32);
RT_CHECK_LAYOUT(Material, 208);
RT_CHECK_LAYOUT(TriangleAttributes, 80);
RT_CHECK_LAYOUT(TextureInfo, 16);
RT_CHECK_LAYOUT(Light, 112);
RT_CHECK_LAYOUT(Camera, 96);
RT_CHECK_LAYOUT(Filter, 16);
RT_CHECK_LAYOUT(FrameWindow, 32);
RT_CHECK_LAYOUT(SceneConstants, 80);
RT_CHECK_LAYOUT(SdfNode, 80);
RT_CHECK_LAYOUT(SdfObject, 48);
static_assert(offsetof(SdfNode, params) == 48 && offsetof(SdfNode, op) == 64 && offsetof(SdfNode, k) == 72,
              "SdfNode fields");
static_assert(offsetof(SdfObject, first) == 32 && offsetof(SdfObject, object) == 44, "SdfObject fields");
RT_CHECK_LAYOUT(GBufferSample, 64);
static_assert(offsetof(Material, ka) == 96 && offsetof(Material, texture) == 140 && offsetof(Material, model) == 144 &&
                  offsetof(Material, glossy_samples) == 164 && offsetof(Material, normal_scale) == 180 &&
                  offsetof(Material, alpha_texture) == 196,
              "Material fields");
static_assert(offsetof(Light, kc) == 48 && offsetof(Light, cos_inner) == 64 && offsetof(Light, edge1) == 80,
              "Light fields");
static_assert(offsetof(Camera, width) == 64 && offsetof(Camera, cone) == 80, "Camera fields");
static_assert(offsetof(PathState, pixel) == 16 && offsetof(PathState, kind) == 22 &&
                  offsetof(PathState, cone_width) == 24 && offsetof(PathState, sample) == 28,
              "PathState fields");
static_assert(offsetof(MediumStack, count) == 16, "MediumStack fields");
static_assert(offsetof(ShadowRay, radiance) == 32, "ShadowRay fields");
static_assert(offsetof(SceneConstants, num_lights) == 32 && offsetof(SceneConstants, child_slots) == 64,
              "SceneConstants fields");
static_assert(offsetof(GBufferSample, object) == 48 && offsetof(GBufferSample, prim) == 56, "GBufferSample fields");
#endif

#endif /* RAYTREE_TYPES_H */
