#!/usr/bin/env bash
# bench/speed_error.sh [options]: the speed-against-error report (README.md, "Benchmarks"). For each knob that trades
# render time for accuracy (samples per pixel: regular, jittered, adaptive with several thresholds; the ray-tree
# depth limit; the weight cutoff; float against double; BVH build quality; robust against naive intersection; glossy
# rays per lobe) it renders scenes/whitted.json, scenes/teapot.json and bench/gallery/spheres_grid.json (Cook-Torrance
# spheres) with the OpenCL backend at a modest size, takes the median
# render time of several runs, and compares each image with OpenImageIO's idiff against a converged reference
# (double precision, 256 regular samples per pixel, 64 glossy rays, depth 10, no weight cutoff; rendered once, cached in
# bench/out/reference/). Writes bench/out/speed_error.csv and bench/out/speed_error.png (time against RMSE, log
# scales, one panel per scene, the Pareto front marked). Options: --size WxH (default 160x120), --runs N (3),
# --scenes "a.json b.json", --out DIR. Needs build/raytree (RAYTREE overrides), idiff (openimageio-tools) and
# /usr/bin/python3 with python3-matplotlib. Run from the repository root.
set -euo pipefail
raytree=${RAYTREE:-build/raytree}
[[ -x $raytree ]] || { echo "speed_error.sh: no $raytree (build first, or set RAYTREE)" >&2; exit 1; }
command -v idiff > /dev/null || { echo "speed_error.sh: no idiff (apt-get install openimageio-tools)" >&2; exit 1; }
/usr/bin/python3 -c "import matplotlib" 2> /dev/null ||
  { echo "speed_error.sh: /usr/bin/python3 lacks matplotlib (apt-get install python3-matplotlib)" >&2; exit 1; }
exec /usr/bin/python3 "$(dirname "$0")/speed_error.py" --raytree "$raytree" "$@"
