/* surface.h: what shading knows about a hit: position, geometric and shading normals, texture coordinates
 * and the object colour there (solid checker, or a bilinear, repeating texture lookup).
 *
 * Shading normals: a triangle with vertex attributes and Phong or Gouraud shading interpolates its vertex
 * normals; the result is turned to the side of the geometric normal that faces the ray, so it never shades
 * the back of a surface. A material's tangent-space normal map (glTF's normalTexture) then tilts it (normal_mapped);
 * materials without one take the same path as before, bit for bit. Spheres get (u, v) from longitude and latitude. SDF
 * objects take the normal from the distance gradient (kernels/sdf.h) and the hit moved onto the surface along it. */
#ifndef RAYTREE_SURFACE_H
#define RAYTREE_SURFACE_H

#include "bvh.h"
#include "cone.h"
#include "microfacet.h"
#include "params.h"

/* Everything shading reads besides the geometry: a parameter group (kernels/params.h) of the kernels that shade. */
#define SHADING_DATA_LIST(VALUE, BUFFER)       \
  BUFFER(const Material, materials)            \
  BUFFER(const Light, lights)                  \
  BUFFER(const TriangleAttributes, attributes) \
  BUFFER(const TextureInfo, textures)          \
  BUFFER(const float4, texels)
#define SHADING_DATA_PARAMS GROUP_PARAMS(SHADING_DATA_LIST)
#define SHADING_DATA_ARGS GROUP_ARGS(SHADING_DATA_LIST)

typedef struct ShadingData {
  GROUP_FIELDS(SHADING_DATA_LIST)
} ShadingData;

INLINE ShadingData shading_data(SHADING_DATA_PARAMS) {
  ShadingData s;
  GROUP_ASSIGN(SHADING_DATA_LIST)
  return s;
}

typedef struct SurfacePoint {
  float3 p;    /* the hit position */
  float3 ng;   /* geometric unit normal, turned to face the incoming ray */
  float3 n;    /* shading unit normal, on the same side as ng */
  float3 bary; /* a triangle's barycentrics (weights of v0, v1, v2) */
  float u, v;  /* texture coordinates */
  uint material;
  uint object;
  uint shading;  /* SHADING_* */
  uint triangle; /* the triangle's index, or NO_INDEX */
  int front;     /* 1 when the ray hit the side the primitive's normal points to */
  float3 dir;    /* the ray's unit direction */
  float cone;    /* the width of the ray's cone at the hit (cone.h), world units; 0 samples textures at the point */
  float
      curvature; /* 1 / R toward the ray (negative where concave: a sphere seen from inside); 0 where flat or unknown */
  float uv_density; /* texture coordinates per world unit at the point (the square root of the uv area over the area) */
} SurfacePoint;

INLINE float3 sample_texture(ShadingData sd, uint index, float u, float v, float texels);

/* The normal of a tangent-space normal map (glTF's normalTexture) at texture coordinates (u, v) of triangle
 * p0 p1 p2 with coordinates uv0 uv1 uv2, about the shading normal n: the texel, 2 c - 1 with x and y times `scale`, in
 * the frame of the triangle's tangent (dP/du) and bitangent (dP/dv), both made orthogonal to n (Gram-Schmidt, with
 * the bitangent's handedness from the texture coordinates: mirrored uvs flip it). The frame is per triangle (from
 * its positions and texture coordinates, as MikkTSpace starts before it averages tangents across vertices), so a
 * coarse curved mesh may show its triangles in the bumps. n where the coordinates are degenerate. */
INLINE float3 normal_mapped(ShadingData sd, uint texture, float scale, float3 n, float3 p0, float3 p1, float3 p2,
                            float4 uv01, float4 uv2, float u, float v) {
  float3 e1 = p1 - p0, e2 = p2 - p0; /* corner k's coordinates: uv01.xy, uv01.zw, uv2.xy */
  float du1 = uv01.z - uv01.x, dv1 = uv01.w - uv01.y, du2 = uv2.x - uv01.x, dv2 = uv2.y - uv01.y;
  float det = du1 * dv2 - du2 * dv1;
  if (!(fabs(det) > 0.0f)) return n;
  float3 t = (e1 * dv2 - e2 * dv1) / det, b = (e2 * du1 - e1 * du2) / det;
  t = t - dot(n, t) * n;
  if (!(dot(t, t) > 0.0f) || !isfinite3(t)) return n;
  t = normalize(t);
  float3 bt = cross(n, t);
  if (dot(bt, b) < 0.0f) bt = -bt;
  float3 c = sample_texture(sd, texture, u, v, 0.0f) * 2.0f - make_float3(1.0f, 1.0f, 1.0f);
  float3 m = (c.x * scale) * t + (c.y * scale) * bt + c.z * n;
  return dot(m, m) > 0.0f && isfinite3(m) ? normalize(m) : n;
}

INLINE void triangle_surface(SceneGeometry g, ShadingData sd, uint index, Hit hit, SurfacePoint* sp) {
  Triangle tri = triangle_at(g, index);
  float3 p0 = to_float3(tri.v0), p1 = to_float3(tri.v1), p2 = to_float3(tri.v2);
  sp->bary = make_float3(1.0f - hit.u - hit.v, hit.u, hit.v);
  sp->p = sp->bary.x * p0 + sp->bary.y * p1 + sp->bary.z * p2;
  sp->ng = normalize(cross(p1 - p0, p2 - p0));
  sp->n = sp->ng;
  sp->material = tri.material;
  sp->object = tri.object;
  sp->triangle = index;
  if (!FEATURE(FEATURE_SURFACE_DETAIL) || tri.attributes == NO_INDEX) return;
  GLOBAL const TriangleAttributes* a = &sd.attributes[tri.attributes];
  sp->u = sp->bary.x * a->uv01.x + sp->bary.y * a->uv01.z + sp->bary.z * a->uv2.x;
  sp->v = sp->bary.x * a->uv01.y + sp->bary.y * a->uv01.w + sp->bary.z * a->uv2.y;
  float uv_area =
      fabs((a->uv01.z - a->uv01.x) * (a->uv2.y - a->uv01.y) - (a->uv2.x - a->uv01.x) * (a->uv01.w - a->uv01.y));
  float area = length(cross(p1 - p0, p2 - p0));
  sp->uv_density = area > 0.0f ? sqrt(uv_area / area) : 0.0f;
  if (tri.shading != SHADING_FLAT) {
    float3 n = sp->bary.x * to_float3(a->n0) + sp->bary.y * to_float3(a->n1) + sp->bary.z * to_float3(a->n2);
    if (dot(n, n) > 0.0f && isfinite3(n)) {
      sp->n = normalize(n);
      sp->shading = tri.shading;
    }
  }
  GLOBAL const Material* m = &sd.materials[tri.material];
  if (m->normal_texture != NO_INDEX) {
    sp->n = normal_mapped(sd, m->normal_texture, m->normal_scale, sp->n, p0, p1, p2, a->uv01, a->uv2, sp->u, sp->v);
    sp->shading = SHADING_PHONG;
  }
}

/* The gradient is taken over the hit epsilon, so it is smooth at the scale the march resolves. */
INLINE void sdf_surface(SceneGeometry g, uint index, float3 o, float3 d, Hit hit, SurfacePoint* sp) {
  GLOBAL const SdfObject* obj = &g.sdf_objects[index];
  GLOBAL const SdfNode* n = g.sdf_nodes + obj->first;
  float3 p = o + hit.t * d;
  float3 ng = sdf_normal(n, obj->count, p, sdf_epsilon(obj, hit.t * length(d)));
  if (dot(ng, ng) == 0.0f) ng = -normalize(d); /* a degenerate gradient: face the ray */
  sp->ng = ng;
  sp->n = ng;
  sp->p = p - ng * sdf_eval(n, obj->count, p);
  sp->material = obj->material;
  sp->object = obj->object;
}

/* The curvature of an SDF object's surface at sp, toward the ray, over the scale of the cone's width w (at least
 * a hundredth of the object's smallest extent, where rounding does not swamp the second differences). */
INLINE float sdf_surface_curvature(SceneGeometry g, uint index, SurfacePoint sp, float w) {
  GLOBAL const SdfObject* obj = &g.sdf_objects[index];
  float3 size = to_float3(obj->hi) - to_float3(obj->lo);
  float h = fmax(w, 0.01f * fmin(size.x, fmin(size.y, size.z)));
  float c = sdf_curvature(g.sdf_nodes + obj->first, obj->count, sp.p, h);
  return sp.front ? c : -c;
}

/* Whether shading m reads the point's texture coordinates (a sphere computes them only then: atan2 and asin are
 * a tenth of shade_surface's time on PoCL). */
INLINE int material_reads_uv(GLOBAL const Material* m) {
  return m->texture != NO_INDEX || m->pbr_texture != NO_INDEX || m->normal_texture != NO_INDEX;
}

INLINE SurfacePoint surface_point(SceneGeometry g, ShadingData sd, Ray ray, Hit hit) {
  SurfacePoint sp;
  uint kind = prim_kind(hit.prim), index = prim_index(hit.prim);
  float3 o = to_float3(ray.org), d = to_float3(ray.dir);
  sp.u = sp.v = 0.0f;
  sp.bary = make_float3(1.0f, 0.0f, 0.0f);
  sp.shading = SHADING_FLAT;
  sp.triangle = NO_INDEX;
  sp.dir = normalize(d);
  sp.cone = 0.0f;
  sp.curvature = 0.0f;
  sp.uv_density = 0.0f;
  if (FEATURE(FEATURE_TRIANGLES) && kind == PRIM_TRIANGLE) {
    triangle_surface(g, sd, index, hit, &sp);
  } else if (FEATURE(FEATURE_SPHERES) && kind == PRIM_SPHERE) {
    GLOBAL const Sphere* s = sphere_at(g, index);
    float3 c = to_float3(s->center_radius);
    sp.ng = normalize(o + hit.t * d - c);
    sp.p = c + s->center_radius.w * sp.ng; /* re-projected onto the sphere */
    sp.n = sp.ng;
    if (FEATURE(FEATURE_SURFACE_DETAIL) && material_reads_uv(&sd.materials[s->material])) {
      sp.u = 0.5f + atan2(sp.ng.z, sp.ng.x) * (0.5f / M_PI_F);
      sp.v = 0.5f + asin(clamp(sp.ng.y, -1.0f, 1.0f)) * (1.0f / M_PI_F);
      /* du/ds = 1 / (2 pi R cos(latitude)), dv/ds = 1 / (pi R): their geometric mean */
      float cos_lat = sqrt(fmax(1.0f - sp.ng.y * sp.ng.y, 1e-6f));
      sp.uv_density = 1.0f / (M_PI_F * s->center_radius.w * sqrt(2.0f * cos_lat));
    }
    sp.material = s->material;
    sp.object = s->object;
    sp.curvature = 1.0f / s->center_radius.w; /* turned negative below if the ray is inside */
  } else if (FEATURE(FEATURE_SDF) && kind == PRIM_SDF) {
    sdf_surface(g, index, o, d, hit, &sp);
  } else {
    GLOBAL const Plane* pl = &g.planes[index];
    sp.ng = to_float3(pl->normal_d);
    sp.n = sp.ng;
    sp.p = o + hit.t * d;
    sp.material = pl->material;
    sp.object = pl->object;
  }
  sp.front = dot(sp.ng, d) < 0.0f;
  if (!sp.front) sp.ng = -sp.ng, sp.curvature = -sp.curvature;
  if (dot(sp.n, sp.ng) < 0.0f) sp.n = -sp.n;
  return sp;
}

/* Mip level `level` of texture t (types.h: the levels follow the image in the texel buffer), as a TextureInfo. */
INLINE TextureInfo texture_level(TextureInfo t, uint level) {
  for (uint l = 0; l < level; ++l) {
    t.offset += t.width * t.height;
    t.width = max(1u, t.width / 2u);
    t.height = max(1u, t.height / 2u);
  }
  return t;
}

INLINE float4 texel(ShadingData sd, TextureInfo t, int x, int y) {
  x %= (int)t.width;
  y %= (int)t.height;
  if (x < 0) x += (int)t.width;
  if (y < 0) y += (int)t.height;
  return sd.texels[t.offset + (uint)y * t.width + (uint)x];
}

/* Bilinear, repeating lookup in one level; v = 0 is the bottom row. */
INLINE float3 sample_level(ShadingData sd, TextureInfo t, float u, float v) {
  float x = (u - floor(u)) * (float)t.width - 0.5f, y = (1.0f - (v - floor(v))) * (float)t.height - 0.5f;
  float fx = floor(x), fy = floor(y);
  int x0 = (int)fx, y0 = (int)fy;
  float ax = x - fx, ay = y - fy;
  float4 top = texel(sd, t, x0, y0) * (1.0f - ax) + texel(sd, t, x0 + 1, y0) * ax;
  float4 bottom = texel(sd, t, x0, y0 + 1) * (1.0f - ax) + texel(sd, t, x0 + 1, y0 + 1) * ax;
  return to_float3(top * (1.0f - ay) + bottom * ay);
}

/* The texture at (u, v) for a footprint `texels` texels of the image wide: bilinear in the image up to one texel,
 * trilinear between the two mip levels around log2(texels) beyond (the coarsest level at most). */
INLINE float3 sample_texture(ShadingData sd, uint index, float u, float v, float texels) {
  TextureInfo t = sd.textures[index];
  float lod = texels > 1.0f && t.levels > 1u ? fmin(log2(texels), (float)(t.levels - 1u)) : 0.0f;
  if (!(lod > 0.0f)) return sample_level(sd, t, u, v);
  uint l0 = (uint)lod;
  float f = lod - (float)l0;
  float3 a = sample_level(sd, texture_level(t, l0), u, v);
  if (f <= 0.0f || l0 + 1u >= t.levels) return a;
  return a * (1.0f - f) + sample_level(sd, texture_level(t, l0 + 1u), u, v) * f;
}

/* The width, in texels of texture `index`'s image, of the footprint of the ray's cone at sp (cone.h): the cone's
 * width stretched by 1 / |cos| along the surface (the footprint's long axis), times the texture coordinates per
 * world unit there (sp.uv_density) and the image's size. 0 when there is no cone. */
INLINE float texture_footprint(ShadingData sd, uint index, SurfacePoint sp) {
  if (!(sp.cone > 0.0f)) return 0.0f;
  TextureInfo t = sd.textures[index];
  float along = sp.cone / fmax(fabs(dot(sp.dir, sp.ng)), 1e-3f);
  return along * sp.uv_density * sqrt((float)t.width * (float)t.height);
}

/* The object colour at the point: the texture (times color) if there is one, else the solid checker or
 * the plain colour. The checker cell is taken half a cell behind the surface, so a plane lying exactly on
 * a cell boundary gets one stable colour instead of rounding noise; it is box-filtered over the footprint of the
 * ray's cone (cone.h), so it is the colour at the point when sp.cone is 0. Its cells are anchored to world
 * coordinates: the material's phase (types.h, Material) adds the working origin, in cells modulo 2
 * (host/scene/floating_origin.h). Textures take the mip level of that footprint (sample_texture). */
INLINE float3 material_color(ShadingData sd, GLOBAL const Material* m, SurfacePoint sp) {
  float3 od = to_float3(m->color);
  if (!FEATURE(FEATURE_SURFACE_DETAIL)) return od;
  if (m->texture != NO_INDEX)
    return od * sample_texture(sd, m->texture, sp.u, sp.v, texture_footprint(sd, m->texture, sp));
  if (m->pattern == PATTERN_CHECKER) {
    float3 q = (sp.p - (0.5f * m->pattern_scale) * sp.ng) / m->pattern_scale +
               make_float3(m->color.w, m->color2.w, m->emission.w);
    float3 h = cone_footprint(sp.cone / m->pattern_scale, sp.dir, sp.ng);
    float share = filtered_checker(q, h);
    od = od * (1.0f - share) + to_float3(m->color2) * share; /* exactly either colour at share 0 or 1 */
  }
  return od;
}

/* The microfacet parameters of Cook-Torrance material m at sp, whose base colour is od (material_color): the
 * metallic-roughness texture, where there is one, scales roughness by its G and metallic by its B channel (glTF). */
INLINE Microfacet material_microfacet(ShadingData sd, GLOBAL const Material* m, SurfacePoint sp, float3 od) {
  Microfacet p;
  p.base = od;
  p.metallic = m->metallic;
  p.roughness = m->roughness;
  if (FEATURE(FEATURE_SURFACE_DETAIL) && m->pbr_texture != NO_INDEX) {
    float3 t = sample_texture(sd, m->pbr_texture, sp.u, sp.v, texture_footprint(sd, m->pbr_texture, sp));
    p.roughness *= t.y;
    p.metallic *= t.z;
  }
  p.alpha = p.roughness * p.roughness;
  p.f0 = microfacet_f0(m->ior, m->specular);
  p.f90 = m->specular;
  p.transmission = m->transmission;
  p.ior = m->ior;
  p.exact_fresnel = m->transmission > 0.0f && !m->thin;
  return p;
}

#endif /* RAYTREE_SURFACE_H */
