#!/usr/bin/env bash
# bench/gallery.sh [OUTDIR]: renders every scene of scenes/ and every scene of ../shared/scenes that raytree loads
# (README.md, "Gallery") with the OpenCL backend, each at its own size scaled down to fit 640x480, and again with
# Embree for its times; writes OUTDIR/NAME.png, OUTDIR/index.md (a table of primitive counts, load, BVH build and
# render times and the device memory of the geometry, from `raytree render --stats`) and OUTDIR/contact_sheet.png.
# Without ../shared/scenes it says so and renders scenes/ only. Run from the repository root after building:
#   bash bench/gallery.sh [OUTDIR]        (default gallery/, which git ignores)
# RAYTREE overrides the binary (build/raytree); GALLERY_EMBREE=0 skips the Embree renders.
set -euo pipefail

outdir=${1:-gallery}
raytree=${RAYTREE:-build/raytree}
sheet_tool=$(dirname "$raytree")/bench/raytree_contact_sheet
shared=../shared/scenes
max_size=640x480
embree=${GALLERY_EMBREE:-1}

[[ -x $raytree ]] || { echo "gallery.sh: no $raytree (build first, or set RAYTREE)" >&2; exit 1; }
[[ -d scenes && -d bench/gallery ]] || { echo "gallery.sh: run it from the repository root" >&2; exit 1; }
mkdir -p "$outdir"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# NAME SCENE pairs, in gallery order: the repository's scenes, raytree's framings of shared meshes (bench/gallery/),
# then the shared scenes as they are.
scenes=(
  whitted scenes/whitted.json
  showcase scenes/showcase.json
  cornell_box scenes/cornell.json
  teapot scenes/teapot.json
  spd_teapot scenes/spd_teapot.nff
  spheres_grid bench/gallery/spheres_grid.json
)
shared_scenes=(
  sibenik bench/gallery/sibenik.json
  sponza bench/gallery/sponza.json
  dragon_phong bench/gallery/dragon_phong.json
  stanford_bunny "$shared/stanford_bunny/stanford-bunny.obj"
  dragon_res4 "$shared/stanford_dragon/dragon_vrip_res4.ply.gz"
  dragon_res3 "$shared/stanford_dragon/dragon_vrip_res3.ply.gz"
  dragon_res2 "$shared/stanford_dragon/dragon_vrip_res2.ply.gz"
  dragon "$shared/stanford_dragon/dragon_vrip.ply.gz"
  spd_balls "$shared/spd_haines/balls.nff"
  spd_mount "$shared/spd_haines/mount.nff"
  spd_tetra "$shared/spd_haines/tetra.nff"
  gltf_box "$shared/gltf/Box/Box.glb"
  gltf_duck "$shared/gltf/Duck/Duck.glb"
  gltf_suzanne "$shared/gltf/Suzanne/glTF/Suzanne.gltf"
  gltf_lights_punctual_lamp "$shared/gltf/LightsPunctualLamp/glTF/LightsPunctualLamp.gltf"
  gltf_glass_vase_flowers "$shared/gltf/GlassVaseFlowers/GlassVaseFlowers.glb"
  gltf_iridescence_suzanne "$shared/gltf/IridescenceSuzanne/IridescenceSuzanne.glb"
)
if [[ -d $shared ]]; then
  scenes+=("${shared_scenes[@]}")
else
  echo "gallery.sh: $shared not found: skipping its $((${#shared_scenes[@]} / 2)) scenes, rendering scenes/ only" >&2
fi

# From a --stats log: the word after KEY on the first line whose first word is PREFIX (after LOG bvh: build), the
# Nth word of that line (word LOG scene: 2), or all of the line after "PREFIX: " (line LOG image).
after() {
  awk -v prefix="$2" -v key="$3" '$1 == prefix { for (i = 2; i < NF; i++) if ($i == key) { v = $(i + 1); sub(/,$/, "", v); print v; exit } }' "$1"
}
word() { awk -v prefix="$2" -v n="$3" '$1 == prefix { print $n; exit }' "$1"; }
line() { sed -n "s/^$2: //p" "$1" | head -n 1; }

# Renders NAME from SCENE with BACKEND to IMAGE, its --stats in $tmp/NAME.BACKEND; fails as raytree does. The
# Embree run's warnings are the OpenCL run's again, so they are not repeated.
render() {
  local name=$1 scene=$2 backend=$3 image=$4 warnings=/dev/stderr
  [[ $backend == opencl ]] || warnings=/dev/null
  "$raytree" render "$scene" -o "$image" --backend "$backend" --max-size "$max_size" --stats --quiet \
    >"$tmp/$name.$backend" 2>"$warnings"
}

# A time in ms to one decimal, or "-" if there is none.
ms() { if [[ -n $1 ]]; then printf '%.1f' "$1"; else printf -- '-'; fi; }

rows=()
images=()
for ((i = 0; i < ${#scenes[@]}; i += 2)); do
  name=${scenes[i]} scene=${scenes[i + 1]}
  if ! render "$name" "$scene" opencl "$outdir/$name.png"; then
    echo "gallery.sh: $name ($scene) failed" >&2
    rows+=("| $name | \`$scene\` | failed | | | | | | | | | |")
    continue
  fi
  cl=$tmp/$name.opencl
  em_build="" em_render=""
  if [[ $embree == 1 ]] && render "$name" "$scene" embree "$tmp/$name.embree.png"; then
    em_build=$(after "$tmp/$name.embree" bvh: build) em_render=$(word "$tmp/$name.embree" render: 2)
  fi
  size=$(line "$cl" image | cut -d, -f1)
  tris=$(word "$cl" scene: 2) spheres=$(word "$cl" scene: 4)
  load=$(ms "$(after "$cl" scene: load)") build=$(ms "$(after "$cl" bvh: build)") rms=$(ms "$(word "$cl" render: 2)")
  em_build=$(ms "$em_build") em_render=$(ms "$em_render") mem=$(after "$cl" device geometry)
  printf '%-26s %7s %7s tris %6s spheres  load %7s ms  build %7s ms  render %7s ms  Embree %7s ms\n' \
    "$name" "$size" "$tris" "$spheres" "$load" "$build" "$rms" "$em_render"
  rows+=("| $name | \`$scene\` | $size | $tris | $spheres | $load | $build | $rms | $em_build | $em_render | $mem | [png]($name.png) |")
  images+=("$outdir/$name.png")
  [[ -n ${opencl_device:-} ]] || opencl_device=$(line "$cl" device)
  [[ $em_build == - || -n ${embree_device:-} ]] || embree_device=$(line "$tmp/$name.embree" device)
done

sheet=""
if [[ -x $sheet_tool && ${#images[@]} -gt 0 ]] && "$sheet_tool" "$outdir/contact_sheet.png" 213 160 6 "${images[@]}"; then
  sheet="![contact sheet](contact_sheet.png)"
else
  echo "gallery.sh: no contact sheet ($sheet_tool missing or failed)" >&2
fi

{
  echo "# raytree gallery"
  echo
  echo "Rendered by \`bash bench/gallery.sh\` on $(date -u '+%Y-%m-%d %H:%M UTC'), commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown),"
  echo "$(nproc) cores ($(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n 1)). Each image is the scene's own size"
  echo "scaled down to fit $max_size. Times in ms from \`raytree render --stats\`: load (reading and parsing the files,"
  echo "computed normals), BVH build (Embree's rtcBuildBVH into raytree's Bvh for OpenCL; Embree's own scene build for"
  echo "Embree) and render (the render loop, without kernel builds). Geometry MiB: the OpenCL device memory of the BVH and"
  echo "the primitives. Scenes under \`bench/gallery/\` are raytree's framings of the shared meshes (cameras, lights and"
  echo "materials chosen for this gallery), not their authors'."
  echo
  echo "- OpenCL: ${opencl_device:-none}"
  echo "- Embree: ${embree_device:-not run}"
  echo
  echo "| scene | file | size | triangles | spheres | load ms | build ms | render ms | Embree build ms | Embree render ms | geometry MiB | image |"
  echo "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|"
  printf '%s\n' "${rows[@]}"
  if [[ -n $sheet ]]; then
    echo
    echo "Contact sheet (row by row in table order):"
    echo
    echo "$sheet"
  fi
} >"$outdir/index.md"
echo "gallery.sh: wrote $outdir/index.md (${#images[@]} images)"
