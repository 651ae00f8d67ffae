#!/usr/bin/env python3
"""bench/farm/scaling.py: what cutting a frame into tiles costs on one machine (README.md, "A render farm").

For a scene at a size it times, each as its own process the way a farm task runs (median of --runs):
  * the whole frame in one `raytree render`;
  * the frame as 1, 2, 4 and 16 tiles (--tiles), one `raytree render --tile I/N` after another, then
    `raytree merge`: the sum of the tasks (the machine time the farm pays), the slowest task (the frame time of a
    farm with a node per tile), and the merge;
  * a task's start, from its --stats: scene load, BVH build and flatten, kernels built or loaded, device upload,
    and the rest of the process (wall time less the render), with the shared kernel cache warm and cold (an empty
    XDG_CACHE_HOME: what every task of a farm would pay without the cache and render.sbatch's warm-up job).
Then, on paper, a frame of --paper-size on --nodes nodes: the slowest task's start plus its share of the whole
frame's render time (scaled from this size by pixels, times the tile imbalance measured here), plus the merge.

  python3 bench/farm/scaling.py [--scene S] [--size WxH] [--tiles "1 2 4 16"] [--runs N] [--raytree PATH]
                                [--paper-size 3840x2160] [--nodes 100] [-- RENDER_ARGS...]

Prints a markdown table. Run it from the repository root on a quiet machine.
"""
import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time


def run(cmd, env=None):
    t0 = time.monotonic()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    wall = (time.monotonic() - t0) * 1000.0
    if p.returncode != 0:
        sys.exit(f"scaling.py: {' '.join(cmd)} exited {p.returncode}:\n{p.stdout}")
    return wall, p.stdout


def stat(out, pattern, default=0.0):
    m = re.search(pattern, out)
    return float(m.group(1)) if m else default


def start_cost(out, wall):
    """The parts of a task's start, in ms, from its --stats."""
    load = stat(out, r"scene: .* load ([\d.]+) ms")
    build = stat(out, r"bvh: .* build ([\d.]+) ms") + stat(out, r"flatten ([\d.]+) ms")
    upload = stat(out, r"; upload ([\d.]+) ms")
    kernels = stat(out, r"built or loaded in ([\d.]+) ms")
    render = stat(out, r"\nrender: ([\d.]+) ms")
    return {"load": load, "bvh": build, "kernels": kernels, "upload": upload, "render": render,
            "rest": wall - load - build - kernels - upload - render, "wall": wall}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default="scenes/whitted.json")
    ap.add_argument("--size", default="640x480")
    ap.add_argument("--tiles", default="1 2 4 16")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--raytree", default=os.environ.get("RAYTREE", "build/raytree"))
    ap.add_argument("--paper-size", default="3840x2160")
    ap.add_argument("--nodes", type=int, default=100)
    ap.add_argument("render_args", nargs="*")
    a = ap.parse_args()
    w, h = (int(v) for v in a.size.split("x"))
    pw, ph = (int(v) for v in a.paper_size.split("x"))
    base = [a.raytree, "render", a.scene, "--width", str(w), "--height", str(h), "--quiet", "--stats"] + a.render_args
    work = tempfile.mkdtemp(prefix="raytree-scaling-")
    warm_env = dict(os.environ, XDG_CACHE_HOME=os.path.join(work, "cache"))
    try:
        run(base + ["-o", os.path.join(work, "warmup.exr")], warm_env)  # fills the kernel cache and device profile
        walls, outs = [], []
        for _ in range(a.runs):
            wall, out = run(base + ["-o", os.path.join(work, "whole.exr")], warm_env)
            walls.append(wall)
            outs.append(out)
        whole = statistics.median(walls)
        whole_render = statistics.median(stat(o, r"\nrender: ([\d.]+) ms") for o in outs)
        print(f"# {a.scene} at {w}x{h}, {a.runs} runs (median), {a.raytree} {' '.join(a.render_args)}\n")
        print(f"whole frame, one process: {whole:.0f} ms wall, of which rendering {whole_render:.0f} ms\n")
        print("| tiles | sum of tasks (ms) | vs whole | slowest task (ms) | mean task start (ms) | merge (ms) |")
        print("|---|---|---|---|---|---|")
        imbalance = {}
        for n in (int(t) for t in a.tiles.split()):
            sums, slowest, starts, merges = [], [], [], []
            for _ in range(a.runs):
                parts, task_walls, task_starts, renders = [], [], [], []
                for i in range(n):
                    part = os.path.join(work, f"part_{n}_{i}.exr")
                    wall, out = run(base + ["-o", part, "--tile", f"{i}/{n}"], warm_env)
                    parts.append(part)
                    task_walls.append(wall)
                    s = start_cost(out, wall)
                    task_starts.append(wall - s["render"])
                    renders.append(s["render"])
                mwall, _ = run([a.raytree, "merge", *parts, "-o", os.path.join(work, f"merged_{n}.exr"), "--quiet"])
                sums.append(sum(task_walls))
                slowest.append(max(task_walls))
                starts.append(statistics.mean(task_starts))
                merges.append(mwall)
                imbalance.setdefault(n, []).append(max(renders) / (sum(renders) / n) if sum(renders) > 0 else 1.0)
            s = statistics.median(sums)
            print(f"| {n} | {s:.0f} | {s / whole:.2f}x | {statistics.median(slowest):.0f} | "
                  f"{statistics.median(starts):.0f} | {statistics.median(merges):.0f} |")
        # A task's start, warm cache and cold.
        rows = []
        for label, env in (("warm cache", warm_env), ("cold cache", None)):
            costs = []
            for r in range(a.runs):
                e = env
                if e is None:
                    e = dict(os.environ, XDG_CACHE_HOME=os.path.join(work, f"cold{r}"))
                wall, out = run(base + ["-o", os.path.join(work, "task.exr"), "--tile", "0/16"], e)
                costs.append(start_cost(out, wall))
            med = {k: statistics.median(c[k] for c in costs) for k in costs[0]}
            rows.append((label, med))
        print("\n| a task's start | load | BVH build | kernels | upload | rest of the process | start in all |")
        print("|---|---|---|---|---|---|---|")
        for label, m in rows:
            start = m["wall"] - m["render"]
            print(f"| {label} | {m['load']:.0f} | {m['bvh']:.0f} | {m['kernels']:.0f} | {m['upload']:.0f} | "
                  f"{m['rest']:.0f} | {start:.0f} |")
        # The merge: a fixed start (a 1 x 1 frame's) and a cost per pixel (this frame's less that).
        tiny = base[:3] + ["--width", "1", "--height", "1", "--quiet"]
        run(tiny + ["-o", os.path.join(work, "tiny.exr"), "--tile", "0/1"], warm_env)
        merge_fixed = statistics.median(
            run([a.raytree, "merge", os.path.join(work, "tiny.exr"), "-o", os.path.join(work, "tiny_m.exr"), "--quiet"])[0]
            for _ in range(a.runs))
        merge_per_pixel = max(0.0, (statistics.median(merges) - merge_fixed) / (w * h))
        # On paper.
        warm = rows[0][1]
        start = warm["wall"] - warm["render"]
        per_pixel = whole_render / (w * h)
        n = max(imbalance) if imbalance else 1
        imb = statistics.median(imbalance.get(n, [1.0]))
        render = per_pixel * pw * ph / a.nodes * imb
        merge_guess = merge_fixed + merge_per_pixel * pw * ph
        print(f"\non paper: {pw}x{ph} on {a.nodes} nodes like this one: start {start:.0f} ms + the slowest tile's render "
              f"{render:.0f} ms ({per_pixel * 1e3:.3f} us per pixel here, times the imbalance of {n} tiles, {imb:.2f}) "
              f"+ merge about {merge_guess:.0f} ms ({merge_fixed:.0f} ms to start, then scaled by pixels) = {(start + render + merge_guess) / 1000:.1f} s, "
              f"against {per_pixel * pw * ph / 1000:.1f} s on one node; plus the scheduler's latency")
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
