#!/usr/bin/env python3
"""python_cast.py: scene.cast from Python against the same rays through the C++ API (build/bench/raytree_api_cast),
and rays/s of each backend: PoCL, Intel's CPU runtime (if /opt/raytree-intel holds it, README.md "Devices") and
backend="embree". 1M random rays at the dragon by default; the median of --runs casts after a warm-up, per backend.
Prints a Markdown table (README.md, "Benchmarks"). Run it on a quiet machine:

    /usr/bin/python3 bench/python_cast.py --build build [--scene ../shared/scenes/stanford_dragon/dragon_vrip.ply.gz]
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time

INTEL = "/opt/raytree-intel/lib/libintelocl.so"


def rays(n, seed=1):
    import numpy as np

    rng = np.random.default_rng(seed)
    # From a sphere of radius 0.5 around the dragon's centre, toward random points of its bounding box.
    c = np.array([-0.01, 0.12, 0.0])
    u = rng.normal(size=(n, 3))
    o = c + 0.5 * u / np.linalg.norm(u, axis=1, keepdims=True)
    target = c + rng.uniform(-1, 1, size=(n, 3)) * np.array([0.11, 0.08, 0.05])
    d = target - o
    return np.ascontiguousarray(o, np.float32), np.ascontiguousarray(d / np.linalg.norm(d, axis=1, keepdims=True), np.float32)


def measure(args, backend, device, label):
    import numpy as np
    import raytree

    o, d = rays(args.rays)
    scene = raytree.load(args.scene)
    hits = scene.cast(o, d, backend=backend, device=device)  # warm-up: session, kernels, BVH
    ms = []
    for _ in range(args.runs):
        t0 = time.perf_counter()
        scene.cast(o, d, backend=backend, device=device)
        ms.append((time.perf_counter() - t0) * 1e3)
    py_ms = sorted(ms)[len(ms) // 2]
    with tempfile.NamedTemporaryFile(suffix=".bin") as f:
        f.write(np.hstack([o, d]).astype("<f4").tobytes())
        f.flush()
        out = subprocess.run([os.path.join(args.build, "bench", "raytree_api_cast"), args.scene, f.name, backend, device,
                              str(args.runs)], check=True, capture_output=True, text=True).stdout.split()
    cxx_ms = float(out[3])
    n = args.rays
    print(f"| {label} | {n} | {hits['primitive'].__ge__(0).mean():.3f} | {cxx_ms:.1f} | {n / cxx_ms / 1e3:.2f} | "
          f"{py_ms:.1f} | {n / py_ms / 1e3:.2f} | {100 * (py_ms - cxx_ms) / cxx_ms:+.1f}% |", flush=True)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    p = argparse.ArgumentParser()
    p.add_argument("--build", default=os.path.join(here, "..", "build"))
    p.add_argument("--scene", default=os.path.join(here, "..", "..", "shared", "scenes", "stanford_dragon",
                                                   "dragon_vrip.ply.gz"))
    p.add_argument("--rays", type=int, default=1_000_000)
    p.add_argument("--runs", type=int, default=5)
    p.add_argument("--only", help="an OpenCL platform name (internal: the Intel run in its own environment)")
    args = p.parse_args()
    args.build = os.path.abspath(args.build)
    sys.path.insert(0, os.path.join(args.build, "python"))
    import raytree

    def selector(platform):  # the P:D of the first device of a platform whose name holds `platform`
        found = [d["selector"] for d in raytree.devices() if platform in d["platform"]]
        return found[0] if found else None

    if args.only:
        measure(args, "opencl", selector(args.only), "OpenCL, Intel CPU runtime")
        return
    print("| backend | rays | hit share | C++ API ms | C++ Mrays/s | Python ms | Python Mrays/s | Python overhead |")
    print("|---|---|---|---|---|---|---|---|")
    measure(args, "opencl", selector("Portable Computing Language"), "OpenCL, PoCL")
    if os.path.exists(INTEL):
        d = tempfile.mkdtemp()
        with open(os.path.join(d, "intel.icd"), "w") as f:
            f.write(INTEL + "\n")
        env = dict(os.environ, OCL_ICD_VENDORS=d, LD_LIBRARY_PATH=os.path.dirname(INTEL))
        subprocess.run([sys.executable, __file__, "--build", args.build, "--scene", args.scene, "--rays", str(args.rays),
                        "--runs", str(args.runs), "--only", "Intel"], env=env, check=True)
    else:
        print(f"| OpenCL, Intel CPU runtime | not installed ({INTEL}) | | | | | | |")
    measure(args, "embree", "", "Embree")


if __name__ == "__main__":
    main()
