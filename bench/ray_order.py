#!/usr/bin/env python3
"""ray_order.py: does sorting a wave's secondary rays pay? The camera's hits of a scene (Embree, from the scene's own
camera at 512x384), then two kinds of secondary rays from them: shadow rays to the scene's first point light (any hit)
and rays in random directions of the hemisphere facing the camera (closest hit, the incoherent kind). Each kind in
three orders: pixel order (the order of raytree's wavefront queue, which compaction keeps), sorted by a Morton key
(direction octant, then 10 bits per axis of the origin) and shuffled. `raytree cast` times each file, `--runs` times:
OpenCL one ray per work-item, OpenCL in packets of 16 (`--packets`), and Embree (`--backend embree`, rtcIntersect1 and
rtcOccluded1 over both cores); kernel ms, the median. Prints a Markdown table (bench/TRAVERSAL.md, round seven).
Run it on a quiet machine:

    /usr/bin/python3 bench/ray_order.py --build build [--scene bench/gallery/dragon_phong.json]
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time


def camera_rays(cam, width, height, np):
    pos, look, up = (np.array(cam[k], float) for k in ("position", "look_at", "up"))
    f = look - pos
    f /= np.linalg.norm(f)
    r = np.cross(f, up)
    r /= np.linalg.norm(r)
    u = np.cross(r, f)
    th = np.tan(np.radians(cam.get("fov", 45)) / 2)
    ys, xs = np.mgrid[0:height, 0:width]
    px = (2 * (xs + 0.5) / width - 1) * th * width / height
    py = (1 - 2 * (ys + 0.5) / height) * th
    d = (f + px[..., None] * r + py[..., None] * u).reshape(-1, 3)
    d /= np.linalg.norm(d, axis=1)[:, None]
    return np.repeat(pos[None], len(d), axis=0), d


def morton_order(origins, dirs, np):
    lo, hi = origins.min(0), origins.max(0)
    q = np.clip((origins - lo) / np.maximum(hi - lo, 1e-30) * 1023, 0, 1023).astype(np.uint64)

    def spread(x):  # 10 bits to every third of 30
        for shift, mask in ((16, 0x030000FF), (8, 0x0300F00F), (4, 0x030C30C3), (2, 0x09249249)):
            x = (x | (x << np.uint64(shift))) & np.uint64(mask)
        return x

    key = spread(q[:, 0]) | (spread(q[:, 1]) << np.uint64(1)) | (spread(q[:, 2]) << np.uint64(2))
    for axis in range(3):
        key |= (dirs[:, axis] < 0).astype(np.uint64) << np.uint64(32 + axis)
    t0 = time.perf_counter()
    order = np.argsort(key, kind="stable")
    return order, (time.perf_counter() - t0) * 1e3


def kernel_ms(raytree_bin, scene, path, flags):
    out = subprocess.run([raytree_bin, "cast", scene, "--rays", path, "-o", path + ".hits"] + flags,
                         capture_output=True, text=True, check=True).stderr
    return float(re.findall(r"\(([0-9.]+) ms in the kernel\)", out)[-1])


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    p = argparse.ArgumentParser()
    p.add_argument("--build", default=os.path.join(here, "..", "build"))
    p.add_argument("--scene", default=os.path.join(here, "gallery", "dragon_phong.json"))
    p.add_argument("--runs", type=int, default=3)
    args = p.parse_args()
    args.build = os.path.abspath(args.build)
    sys.path.insert(0, os.path.join(args.build, "python"))
    import numpy as np
    import raytree

    desc = json.load(open(args.scene))
    light = next(np.array(l["position"], float) for l in desc["lights"] if l["type"] == "point")
    o, d = camera_rays(desc["camera"], 512, 384, np)
    hits = raytree.load(args.scene).cast(o, d, backend="embree")
    ok = np.isfinite(hits["t"])
    p_hit = o[ok] + (hits["t"][ok] * (1 - 1e-4))[:, None] * d[ok]  # just in front of the surface
    rng = np.random.default_rng(5)
    hemi = rng.normal(size=p_hit.shape)
    hemi /= np.linalg.norm(hemi, axis=1)[:, None]
    hemi = np.where((np.sum(hemi * d[ok], axis=1) > 0)[:, None], -hemi, hemi)
    kinds = [("shadow", light[None] - p_hit, 0.999, ["--any"]), ("hemisphere", hemi, np.inf, [])]
    modes = [("OpenCL", []), ("OpenCL packets", ["--packets"]), ("Embree", ["--backend", "embree"])]
    print(f"{len(p_hit)} rays of each kind ({args.scene}); kernel ms, the median of {args.runs}\n")
    print("| rays | order | " + " | ".join(m for m, _ in modes) + " | CL/E (one ray) | sort (numpy) ms |")
    print("|---|---|" + "---|" * (len(modes) + 2))
    with tempfile.TemporaryDirectory() as tmp:
        for kind, dirs, tmax, kind_flags in kinds:
            morton, sort_ms = morton_order(p_hit, dirs, np)
            for order_name, order in (("pixel", np.arange(len(p_hit))), ("Morton", morton),
                                      ("shuffled", rng.permutation(len(p_hit)))):
                rays = np.zeros((len(p_hit), 8), np.float32)
                rays[:, 0:3], rays[:, 3:6], rays[:, 7] = p_hit[order], dirs[order], tmax
                path = os.path.join(tmp, f"{kind}_{order_name}.bin")
                rays.tofile(path)
                ms = [sorted(kernel_ms(os.path.join(args.build, "raytree"), args.scene, path, kind_flags + f)
                             for _ in range(args.runs))[(args.runs - 1) // 2] for _, f in modes]
                sort = f"{sort_ms:.1f}" if order_name == "Morton" else ""
                print(f"| {kind} | {order_name} | " + " | ".join(f"{m:.1f}" for m in ms) +
                      f" | {ms[2] / ms[0]:.2f} | {sort} |")


if __name__ == "__main__":
    main()
