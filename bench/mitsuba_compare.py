#!/usr/bin/env python3
"""mitsuba_compare.py: raytree's Cook-Torrance materials against Mitsuba 3 on matched scenes (README.md, "Cook-Torrance
materials": the table). Not needed by the build or CI; a bench tool.

Writes each scene in both formats (raytree JSON and Mitsuba XML, with the OBJ files they share) into OUT, renders both
and prints a markdown table of RMSE (linear radiance), PSNR (dB) and mean FLIP error (NVIDIA's FLIP, PyPI flip-evaluator, LDR) of raytree
against Mitsuba, with the render times, and writes OUT/NAME_side_by_side.png (raytree | Mitsuba | FLIP map) for each.

  grid:   a 5x5 grid of spheres, metallic 0 to 1 (rows) by roughness 0.05 to 1 (columns), under one point light:
          Mitsuba's `direct` integrator against raytree at depth 0.
  glossy: a rough gold sphere and a rough glass sphere in front of an emissive backdrop, over a checker of emitters:
          Mitsuba's `path` integrator at max_depth D + 1 against raytree at depth D (Mitsuba counts the camera
          segment), raytree with --glossy-samples N (default 64) and no weight cutoff.

Mitsuba has no glTF material, so the glTF BRDF is a Python BSDF here (GltfPbr), written from the glTF specification on
Mitsuba's own GGX distribution (mi.MicrofacetDistribution: D, its visible-normal sampling and Smith's G1, from which
the height-correlated G2 = 1 / (1/G1(wi) + 1/G1(wo) - 1)) and Mitsuba's exact dielectric Fresnel: what it checks is
raytree's estimators and light transport (its light units, its glossy rays, its refraction) against an independent
renderer, while tests/kernels/microfacet_test.cpp checks the BRDF's own properties.

Mitsuba and flip-evaluator are not build or CI dependencies; put them in a venv (README.md, "Cook-Torrance materials"):
  python3 -m venv /opt/raytree-bench-venv && /opt/raytree-bench-venv/bin/pip install mitsuba flip-evaluator numpy
Run with another Python (without them) it prints "skipped: mitsuba missing" (or flip-evaluator, numpy) and exits 0.

Usage (from the repository root, after building):
  /opt/raytree-bench-venv/bin/python bench/mitsuba_compare.py [--size 128] [--mitsuba-spp 256] [--raytree-spp 16]
      [--glossy-samples 64] [--depth 6] [--scenes grid,glossy] [--out bench/out/mitsuba] [--raytree build/raytree]
      [--variant scalar_rgb]
The dev loop: --size 64 --mitsuba-spp 64. The final comparison (a quiet machine; the glossy scene takes Mitsuba about
an hour in scalar_rgb on 2 cores): --size 128 --mitsuba-spp 4096 --raytree-spp 64.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

try:
    import numpy as np
except ImportError:
    np = None

ROUGHNESS = [0.05, 0.25, 0.5, 0.75, 1.0]
METALLIC = [0.0, 0.25, 0.5, 0.75, 1.0]


# ------------------------------------------------------------------------------------------------------------------
# Scenes: one description, written out twice.

def grid_scene():
    spheres = []
    for r, metallic in enumerate(METALLIC):  # rows top to bottom: metallic 0 .. 1
        for c, rough in enumerate(ROUGHNESS):
            spheres.append({"center": [(c - 2) * 1.1, (2 - r) * 1.1, 0.0], "radius": 0.5,
                            "material": {"base": [0.9, 0.55, 0.25], "metallic": metallic, "roughness": rough}})
    return {"name": "grid", "camera": {"position": [0, 0, 12], "look_at": [0, 0, 0], "fov": 30},
            "spheres": spheres, "point_light": {"position": [4, 5, 8], "intensity": 300.0}, "emitters": []}


def glossy_scene(out):
    # A checker of emitters on the floor (y = -1), 8 x 6 squares of 0.5, every other one emitting, and a backdrop.
    squares = []
    for i in range(8):
        for k in range(6):
            if (i + k) % 2 == 0:
                x0, z0 = -2.0 + 0.5 * i, -2.5 + 0.5 * k
                squares.append([(x0, -1.0, z0), (x0, -1.0, z0 + 0.5), (x0 + 0.5, -1.0, z0 + 0.5), (x0 + 0.5, -1.0, z0)])
    backdrop = [[(-3.0, -1.0, -3.0), (3.0, -1.0, -3.0), (3.0, 3.0, -3.0), (-3.0, 3.0, -3.0)]]
    write_obj(os.path.join(out, "checker_emitters.obj"), squares)
    write_obj(os.path.join(out, "backdrop.obj"), backdrop)
    return {"name": "glossy", "camera": {"position": [0, 0.6, 5.5], "look_at": [0, -0.1, 0], "fov": 32},
            "spheres": [
                {"center": [-0.75, -0.35, 0.0], "radius": 0.65,
                 "material": {"base": [1.0, 0.78, 0.34], "metallic": 1.0, "roughness": 0.3}},
                {"center": [0.75, -0.35, 0.0], "radius": 0.65,
                 "material": {"base": [1.0, 1.0, 1.0], "metallic": 0.0, "roughness": 0.2, "transmission": 1.0}}],
            "point_light": None,
            "emitters": [{"file": "checker_emitters.obj", "radiance": [2.0, 1.8, 1.5]},
                         {"file": "backdrop.obj", "radiance": [0.3, 0.4, 0.6]}]}


def write_obj(path, quads):
    # Each quad counter-clockwise seen from the side it emits toward (up for the floor, +z for the backdrop).
    with open(path, "w") as f:
        n = 0
        for q in quads:
            for v in q:
                f.write("v %g %g %g\n" % v)
            f.write("f %d %d %d\nf %d %d %d\n" % (n + 1, n + 2, n + 3, n + 1, n + 3, n + 4))
            n += 4


def raytree_json(scene, size, depth):
    mats, objects = {}, []
    for i, s in enumerate(scene["spheres"]):
        m = s["material"]
        mat = {"model": "cook-torrance", "color": m["base"], "metallic": m["metallic"], "roughness": m["roughness"],
               "ka": 0}
        if m.get("transmission"):
            mat["transmission"] = m["transmission"]
        mats["s%d" % i] = mat
        objects.append({"type": "sphere", "center": s["center"], "radius": s["radius"], "material": "s%d" % i})
    for i, e in enumerate(scene["emitters"]):
        mats["e%d" % i] = {"color": [0, 0, 0], "ka": 0, "kd": 0, "emission": e["radiance"]}
        objects.append({"type": "mesh", "file": e["file"], "material": "e%d" % i, "shading": "flat"})
    cam = dict(scene["camera"], width=size, height=size)
    doc = {"version": 1, "camera": cam, "background": [0, 0, 0], "ambient": [0, 0, 0],
           "ray_tree": {"max_depth": depth, "min_weight": 0}, "materials": mats, "objects": objects}
    if scene["point_light"]:
        # raytree's light intensities carry pi (its Cook-Torrance lights add pi f (n.l) Ip / d^2): Ip = I / pi.
        ip = scene["point_light"]["intensity"] / math.pi
        doc["lights"] = [{"type": "point", "position": scene["point_light"]["position"], "intensity": [ip] * 3,
                          "attenuation": [0, 0, 1]}]
    return doc


def mitsuba_xml(scene, size, spp, depth):
    v = lambda p: "%r, %r, %r" % tuple(p)
    cam = scene["camera"]
    lines = ['<scene version="3.0.0">']
    if scene["point_light"]:
        lines.append('  <integrator type="direct"/>')
    else:
        lines.append('  <integrator type="path"><integer name="max_depth" value="%d"/></integrator>' % (depth + 1))
    lines += ['  <sensor type="perspective">',
              '    <float name="fov" value="%r"/><string name="fov_axis" value="y"/>' % cam["fov"],
              '    <transform name="to_world"><lookat origin="%s" target="%s" up="0, 1, 0"/></transform>'
              % (v(cam["position"]), v(cam["look_at"])),
              '    <sampler type="independent"><integer name="sample_count" value="%d"/></sampler>' % spp,
              '    <film type="hdrfilm"><integer name="width" value="%d"/><integer name="height" value="%d"/>'
              '<rfilter type="box"/><string name="pixel_format" value="rgb"/></film>' % (size, size),
              '  </sensor>']
    for s in scene["spheres"]:
        m = s["material"]
        lines.append('  <shape type="sphere"><point name="center" value="%s"/><float name="radius" value="%r"/>'
                     % (v(s["center"]), s["radius"]))
        lines.append('    <bsdf type="gltf_pbr"><float name="base_r" value="%r"/><float name="base_g" value="%r"/>'
                     '<float name="base_b" value="%r"/><float name="metallic" value="%r"/>'
                     '<float name="roughness" value="%r"/><float name="transmission" value="%r"/></bsdf></shape>'
                     % (m["base"][0], m["base"][1], m["base"][2], m["metallic"], m["roughness"],
                        m.get("transmission", 0.0)))
    for e in scene["emitters"]:
        lines.append('  <shape type="obj"><string name="filename" value="%s"/><boolean name="face_normals" value="true"/>'
                     '<bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>'
                     '<emitter type="area"><rgb name="radiance" value="%s"/></emitter></shape>'
                     % (e["file"], v(e["radiance"])))
    if scene["point_light"]:
        i = scene["point_light"]["intensity"]
        lines.append('  <emitter type="point"><point name="position" value="%s"/><rgb name="intensity" value="%r"/>'
                     '</emitter>' % (v(scene["point_light"]["position"]), i))
    lines.append('</scene>')
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------------------------------------------------------
# The glTF BSDF for Mitsuba (the glTF specification, Appendix B; KHR_materials_transmission as a rough dielectric
# interface with the exact Fresnel, as raytree's kernels/microfacet.h).

def register_gltf_bsdf(mi, dr):
    def schlick_weight(c):
        m = min(max(1.0 - c, 0.0), 1.0)
        return m ** 5

    class GltfPbr(mi.BSDF):
        def __init__(self, props):
            mi.BSDF.__init__(self, props)
            self.base = mi.Color3f(props["base_r"], props["base_g"], props["base_b"])
            self.metallic = props["metallic"]
            self.roughness = props["roughness"]
            self.transmission = props["transmission"] if "transmission" in props else 0.0
            self.alpha = max(self.roughness * self.roughness, 1e-4)
            self.eta = 1.5
            self.f0 = ((self.eta - 1) / (self.eta + 1)) ** 2
            self.distr = mi.MicrofacetDistribution(mi.MicrofacetType.GGX, self.alpha, True)
            if self.transmission > 0:
                flags = mi.BSDFFlags.GlossyReflection | mi.BSDFFlags.GlossyTransmission | mi.BSDFFlags.FrontSide \
                    | mi.BSDFFlags.BackSide
            else:
                flags = mi.BSDFFlags.GlossyReflection | mi.BSDFFlags.DiffuseReflection | mi.BSDFFlags.FrontSide
            self.m_flags = flags
            self.m_components = [flags]

        # Height-correlated Smith from Mitsuba's G1 (1 / G1 = 1 + Lambda).
        def g2(self, wi, wo, m):
            return 1.0 / (1.0 / self.distr.smith_g1(wi, m) + 1.0 / self.distr.smith_g1(wo, m) - 1.0)

        def metal_fresnel(self, c):
            return self.base + (mi.Color3f(1.0) - self.base) * schlick_weight(c)

        # Opaque: (1 - m)(1 - F_d) base / pi + ((1 - m) F_d + m F_m) D V, F_d Schlick's with f0.
        def eval_opaque(self, wi, wo):
            if wi.z <= 0 or wo.z <= 0:
                return mi.Color3f(0.0)
            h = dr.normalize(wi + wo)
            vh = max(dr.dot(wi, h), 0.0)
            fd = self.f0 + (1.0 - self.f0) * schlick_weight(vh)
            f = self.base * ((1 - self.metallic) * (1 - fd) / math.pi)
            spec_f = mi.Color3f((1 - self.metallic) * fd) + self.metallic * self.metal_fresnel(vh)
            d = self.distr.eval(h)
            vis = self.g2(wi, wo, h) / (4.0 * wi.z * wo.z)
            return (f + spec_f * (d * vis)) * wo.z

        # The half vector and the indices for a pair on either side (wi outside when wi.z > 0).
        def eta_pair(self, wi):
            return (1.0, self.eta) if wi.z > 0 else (self.eta, 1.0)

        def dielectric_eval_pdf(self, wi, wo):
            n1, n2 = self.eta_pair(wi)
            flip = 1.0 if wi.z > 0 else -1.0
            wi_l, wo_l = wi * flip, wo * flip  # wi on the +z side
            if wo_l.z > 0:  # reflection
                h = dr.normalize(wi_l + wo_l)
                vh = dr.dot(wi_l, h)
                if vh <= 0:
                    return mi.Color3f(0.0), 0.0
                F = mi.fresnel(vh, n2 / n1)[0]
                d = self.distr.eval(h)
                val = F * d * self.g2(wi_l, wo_l, h) / (4.0 * wi_l.z)
                pdf = F * self.distr.pdf(wi_l, h) / (4.0 * vh)
                return mi.Color3f(val), pdf
            h = -(n1 * wi_l + n2 * wo_l)
            if dr.norm(h) == 0:
                return mi.Color3f(0.0), 0.0
            h = dr.normalize(h)
            if h.z < 0:
                h = -h
            vh, lh = dr.dot(wi_l, h), dr.dot(wo_l, h)
            if vh <= 0 or lh >= 0:
                return mi.Color3f(0.0), 0.0
            F = mi.fresnel(vh, n2 / n1)[0]
            denom = (n1 * vh + n2 * lh) ** 2
            d = self.distr.eval(h)
            # Walter et al. 2007, eq. 21 (radiance, no 1 / eta^2 scaling: as raytree, whose refraction has none)
            val = abs(vh * lh) / abs(wi_l.z) * n2 * n2 * (1 - F) * d * self.g2(wi_l, wo_l, h) / denom
            pdf = (1 - F) * self.distr.pdf(wi_l, h) * n2 * n2 * abs(lh) / denom
            return mi.Color3f(val) * self.base * self.transmission, pdf

        def sample(self, ctx, si, s1, s2, active=True):
            wi = si.wi
            bs = mi.BSDFSample3f()
            bs.eta = 1.0
            bs.sampled_component = 0
            if self.transmission > 0:
                n1, n2 = self.eta_pair(wi)
                flip = 1.0 if wi.z > 0 else -1.0
                wi_l = wi * flip
                h, _ = self.distr.sample(wi_l, s2)
                vh = dr.dot(wi_l, h)
                if vh <= 0:
                    return bs, mi.Color3f(0.0)
                F, cos_t, eta_it, eta_ti = mi.fresnel(vh, n2 / n1)
                if s1 < F:
                    wo_l = mi.reflect(wi_l, h)
                    bs.sampled_type = +mi.BSDFFlags.GlossyReflection
                    if wo_l.z <= 0:
                        return bs, mi.Color3f(0.0)
                else:
                    wo_l = mi.refract(wi_l, h, cos_t, eta_ti)
                    bs.sampled_type = +mi.BSDFFlags.GlossyTransmission
                    bs.eta = eta_it
                    if wo_l.z >= 0:
                        return bs, mi.Color3f(0.0)
                bs.wo = wo_l * flip
                val, pdf = self.dielectric_eval_pdf(wi, bs.wo)
                bs.pdf = pdf
                return bs, (val / pdf if pdf > 0 else mi.Color3f(0.0))
            if wi.z <= 0:
                return bs, mi.Color3f(0.0)
            p_spec = self.spec_probability(wi)
            if s1 < p_spec:
                h, _ = self.distr.sample(wi, s2)
                bs.wo = mi.reflect(wi, h)
                bs.sampled_type = +mi.BSDFFlags.GlossyReflection
            else:
                bs.wo = mi.warp.square_to_cosine_hemisphere(s2)
                bs.sampled_type = +mi.BSDFFlags.DiffuseReflection
            if bs.wo.z <= 0:
                return bs, mi.Color3f(0.0)
            bs.pdf = self.pdf_opaque(wi, bs.wo)
            val = self.eval_opaque(wi, bs.wo)
            return bs, (val / bs.pdf if bs.pdf > 0 else mi.Color3f(0.0))

        def spec_probability(self, wi):
            diffuse = (1 - self.metallic) * (1 - self.transmission)
            return 1.0 if diffuse == 0 else 0.5

        def pdf_opaque(self, wi, wo):
            if wi.z <= 0 or wo.z <= 0:
                return 0.0
            p = self.spec_probability(wi)
            h = dr.normalize(wi + wo)
            vh = dr.dot(wi, h)
            spec = self.distr.pdf(wi, h) / (4.0 * vh) if vh > 0 else 0.0
            return p * spec + (1 - p) * mi.warp.square_to_cosine_hemisphere_pdf(wo)

        def eval(self, ctx, si, wo, active=True):
            if self.transmission > 0:
                return self.dielectric_eval_pdf(si.wi, wo)[0]
            return self.eval_opaque(si.wi, wo)

        def pdf(self, ctx, si, wo, active=True):
            if self.transmission > 0:
                return self.dielectric_eval_pdf(si.wi, wo)[1]
            return self.pdf_opaque(si.wi, wo)

        def eval_pdf(self, ctx, si, wo, active=True):
            return self.eval(ctx, si, wo, active), self.pdf(ctx, si, wo, active)

        def to_string(self):
            return "GltfPbr[]"

    mi.register_bsdf("gltf_pbr", lambda props: GltfPbr(props))


# ------------------------------------------------------------------------------------------------------------------
# Metrics

def srgb(x):
    x = np.clip(x, 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)


def rmse(a, b):  # on linear radiance, unclamped
    return float(np.sqrt(np.mean((a - b) ** 2)))


def psnr(a, b):  # on display values (clamped, sRGB-encoded), peak 1
    mse = float(np.mean((srgb(a) - srgb(b)) ** 2))
    return float("inf") if mse == 0 else 10 * math.log10(1.0 / mse)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", type=int, default=128)
    ap.add_argument("--mitsuba-spp", type=int, default=256)
    ap.add_argument("--raytree-spp", type=int, default=16)
    ap.add_argument("--glossy-samples", type=int, default=64)
    ap.add_argument("--depth", type=int, default=6)
    ap.add_argument("--scenes", default="grid,glossy")
    ap.add_argument("--out", default="bench/out/mitsuba")
    ap.add_argument("--raytree", default="build/raytree")
    ap.add_argument("--backend", default="opencl")
    ap.add_argument("--variant", default="scalar_rgb")
    a = ap.parse_args()
    missing = [name for name, ok in (("numpy", np is not None),) if not ok]
    try:
        import mitsuba as mi
        import drjit as dr
    except ImportError:
        missing.append("mitsuba")
    try:
        import flip_evaluator as flip
    except ImportError:
        missing.append("flip-evaluator")
    if missing:
        print("skipped: %s missing (see the venv command in this file's docstring)" % ", ".join(missing))
        return 0
    if not os.access(a.raytree, os.X_OK):
        print("mitsuba_compare.py: %s is not an executable raytree (build first, or pass --raytree)" % a.raytree,
              file=sys.stderr)
        return 2
    mi.set_variant(a.variant)
    register_gltf_bsdf(mi, dr)
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for name in a.scenes.split(","):
        scene = grid_scene() if name == "grid" else glossy_scene(a.out)
        depth = 0 if name == "grid" else a.depth
        rt_path = os.path.join(a.out, name + ".json")
        with open(rt_path, "w") as f:
            json.dump(raytree_json(scene, a.size, depth), f, indent=1)
        mi_path = os.path.join(a.out, name + ".xml")
        with open(mi_path, "w") as f:
            f.write(mitsuba_xml(scene, a.size, a.mitsuba_spp, depth))
        rt_exr = os.path.join(a.out, name + "_raytree.exr")
        # Jittered (stratified) camera samples: unbiased antialiasing, as Mitsuba's random ones are.
        cmd = [a.raytree, "render", rt_path, "-o", rt_exr, "--spp", str(a.raytree_spp), "--aa", "jittered",
               "--backend", a.backend, "--quiet", "--stats"]
        if name != "grid":
            cmd += ["--glossy-samples", str(a.glossy_samples)]
        t0 = time.time()
        stats = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
        rt_s = time.time() - t0
        render_line = [l for l in stats.splitlines() if l.startswith("render:")]
        t0 = time.time()
        mi_img = np.array(mi.render(mi.load_file(mi_path)))[:, :, :3]
        mi_s = time.time() - t0
        mi.Bitmap(mi_img).write(os.path.join(a.out, name + "_mitsuba.exr"))
        rt_img = np.array(mi.Bitmap(rt_exr).convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.Float32))[:, :, :3]
        ref, test = srgb(mi_img).astype(np.float32), srgb(rt_img).astype(np.float32)
        flip_map, flip_mean, _ = flip.evaluate(ref, test, "LDR")
        p, e = psnr(rt_img, mi_img), rmse(rt_img, mi_img)
        rows.append((name, e, p, float(flip_mean), render_line[0] if render_line else "", rt_s, mi_s))
        fmap = np.asarray(flip_map, np.float32).reshape(a.size, a.size, -1)[:, :, :1]
        side = np.concatenate([np.clip(rt_img, 0, 1), np.clip(mi_img, 0, 1), np.repeat(fmap, 3, axis=2) ** 2.2], axis=1)
        mi.util.write_bitmap(os.path.join(a.out, name + "_side_by_side.png"), side.astype(np.float32))  # sRGB-encodes
        print("%s: RMSE %.4f, PSNR %.2f dB, FLIP %.4f (raytree %.1f s, Mitsuba %.1f s)"
              % (name, e, p, flip_mean, rt_s, mi_s), file=sys.stderr)
    print("| scene | size | raytree | Mitsuba | RMSE | PSNR (dB) | FLIP | raytree time | Mitsuba time |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, e, p, fm, line, rt_s, mi_s in rows:
        how = "depth 0" if name == "grid" else "depth %d, %d glossy rays" % (a.depth, a.glossy_samples)
        mhow = "direct" if name == "grid" else "path, max_depth %d" % (a.depth + 1)
        print("| %s | %dx%d | %s, %d jittered spp | %s, %d spp | %.4f | %.2f | %.4f | %.1f s | %.1f s |"
              % (name, a.size, a.size, how, a.raytree_spp, mhow, a.mitsuba_spp, e, p, fm, rt_s, mi_s))
    return 0


if __name__ == "__main__":
    sys.exit(main())
