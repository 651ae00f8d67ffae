"""speed_error.py: the body of bench/speed_error.sh (see there): renders each knob's settings, times them, compares
them with a cached converged reference through idiff, and writes the CSV and the plot."""
import argparse
import csv
import os
import re
import statistics
import subprocess
import sys

# Each knob's settings: (knob, setting, extra render arguments). The baseline, 16 regular samples with the scene's
# ray tree, float, medium BVH and robust intersection, is the one setting every other knob changes.
BASE = ["--spp", "16", "--aa", "regular"]
CONFIGS = (
    [("spp regular", str(n), ["--spp", str(n), "--aa", "regular"]) for n in (1, 4, 16, 64)]
    + [("spp jittered", str(n), ["--spp", str(n), "--aa", "jittered"]) for n in (4, 16, 64)]
    + [("adaptive+n", "t=%g" % t, ["--spp", "16", "--aa", "adaptive", "--aa-depth", "2", "--aa-threshold", str(t),
                                   "--aa-neighbours"]) for t in (0.03, 0.06, 0.1, 0.2, 0.4)]
    + [("adaptive+c+n", "t=%g" % t, ["--spp", "16", "--aa", "adaptive", "--aa-depth", "2", "--aa-threshold", str(t),
                                     "--aa-centre", "--aa-neighbours"]) for t in (0.03, 0.06, 0.1, 0.2, 0.4)]
    + [("texture filter", "none", BASE + ["--texture-filter", "none"])]
    + [("depth limit", str(d), BASE + ["--depth", str(d)]) for d in (0, 1, 2, 3, 8)]
    + [("weight cutoff", str(w), BASE + ["--min-weight", str(w)]) for w in (0.3, 0.1, 0.03, 0.01, 0.0)]
    + [("precision", "double", BASE + ["--precision", "double"])]
    + [("bvh quality", q, BASE + ["--bvh-quality", q]) for q in ("low", "high")]
    + [("intersection", "naive", BASE + ["--intersect", "naive"])]
    + [("glossy samples", str(n), BASE + ["--glossy-samples", str(n)]) for n in (1, 4, 16, 64)]
)
# Converged: 256 samples per pixel, and 64 glossy rays per lobe where a scene has rough Cook-Torrance surfaces (no
# effect elsewhere); references cached before the glossy knob are those of Whitted-only scenes, so still valid.
REFERENCE = ["--spp", "256", "--aa", "regular", "--precision", "double", "--depth", "10", "--min-weight", "0",
             "--glossy-samples", "64"]


def render(raytree, scene, size, extra, out):
    w, h = size.split("x")
    cmd = [raytree, "render", scene, "--width", w, "--height", h, "--stats", "--quiet", "-o", out] + extra
    text = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    ms = float(re.search(r"^render: ([0-9.]+) ms", text, re.M).group(1))
    spp = float(re.search(r"^samples per pixel: mean ([0-9.e+-]+)", text, re.M).group(1))
    return ms, spp


def compare(reference, image):
    """RMSE, PSNR and the largest error over all channels, as idiff reports them."""
    r = subprocess.run(["idiff", "-v", "-fail", "1e30", "-warn", "1e30", reference, image], capture_output=True, text=True)
    text = r.stdout + r.stderr
    def field(name):
        m = re.search(name + r"\s*=\s*([0-9.e+-]+|inf)", text)
        if not m:
            sys.exit("speed_error: idiff printed no %s for %s:\n%s" % (name, image, text))
        return float(m.group(1))
    return field("RMS error"), field("Peak SNR"), field("Max error")


def pareto(points):
    """Indices of the points no other point beats in both time and RMSE."""
    front, best = [], float("inf")
    for i in sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1])):
        if points[i][1] < best:
            front.append(i)
            best = points[i][1]
    return front


def plot(rows, scenes, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(scenes), figsize=(6.5 * len(scenes), 5.2), squeeze=False)
    knobs = list(dict.fromkeys(r["knob"] for r in rows))
    colours = dict(zip(knobs, plt.rcParams["axes.prop_cycle"].by_key()["color"] * 3))
    for ax, scene in zip(axes[0], scenes):
        mine = [r for r in rows if r["scene"] == scene and r["rmse"] > 0]
        for knob in knobs:
            pts = [r for r in mine if r["knob"] == knob]
            ax.scatter([r["render_ms"] for r in pts], [r["rmse"] for r in pts], label=knob, color=colours[knob], s=28)
            for r in pts:
                ax.annotate(r["setting"], (r["render_ms"], r["rmse"]), fontsize=6, xytext=(3, 2), textcoords="offset points")
        front = [mine[i] for i in pareto([(r["render_ms"], r["rmse"]) for r in mine])]
        ax.step([r["render_ms"] for r in front], [r["rmse"] for r in front], where="post", color="black", lw=1,
                label="Pareto front")
        ax.scatter([r["render_ms"] for r in front], [r["rmse"] for r in front], facecolors="none", edgecolors="black", s=90)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("render time, ms (median)")
        ax.set_ylabel("RMSE against the converged reference")
        ax.set_title(os.path.basename(scene))
        ax.grid(True, which="both", alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--raytree", default="build/raytree")
    p.add_argument("--size", default="160x120")
    p.add_argument("--runs", type=int, default=3)
    p.add_argument("--scenes", default="scenes/whitted.json scenes/teapot.json bench/gallery/spheres_grid.json")
    p.add_argument("--out", default="bench/out")
    a = p.parse_args()
    scenes = a.scenes.split()
    os.makedirs(os.path.join(a.out, "reference"), exist_ok=True)
    os.makedirs(os.path.join(a.out, "images"), exist_ok=True)
    rows = []
    for scene in scenes:
        name = os.path.splitext(os.path.basename(scene))[0]
        ref = os.path.join(a.out, "reference", "%s_%s.exr" % (name, a.size))
        if not os.path.exists(ref):
            print("rendering the reference of %s at %s ..." % (scene, a.size), file=sys.stderr, flush=True)
            render(a.raytree, scene, a.size, REFERENCE, ref)
        for knob, setting, extra in CONFIGS:
            img = os.path.join(a.out, "images", "%s_%s_%s.exr" % (name, knob.replace(" ", "-"), setting))
            runs = [render(a.raytree, scene, a.size, extra, img) for _ in range(a.runs)]
            ms = statistics.median(r[0] for r in runs)
            rmse, psnr, max_err = compare(ref, img)
            rows.append(dict(scene=scene, knob=knob, setting=setting, args=" ".join(extra), spp_mean=runs[0][1],
                             render_ms=ms, runs_ms=" ".join("%.1f" % r[0] for r in runs), rmse=rmse, psnr=psnr,
                             max_error=max_err))
            print("%-22s %-14s %-8s spp %6.2f  %9.1f ms  RMSE %.5f  PSNR %6.2f  max %.4f" %
                  (name, knob, setting, runs[0][1], ms, rmse, psnr, max_err), flush=True)
    csv_path = os.path.join(a.out, "speed_error.csv")
    with open(csv_path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    plot(rows, scenes, os.path.join(a.out, "speed_error.png"))
    print("wrote %s and %s" % (csv_path, os.path.join(a.out, "speed_error.png")), file=sys.stderr)


if __name__ == "__main__":
    main()
