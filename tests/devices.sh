#!/usr/bin/env bash
# tests/devices.sh [BUILD_DIR]: the device matrix. Finds every OpenCL implementation raytree knows how to use on
# this machine (PoCL, Intel's CPU runtime, Mesa's rusticl on llvmpipe, Oclgrind), prints "missing: X" for each
# one that is not installed, selects every device in turn and runs on it:
#   1. raytree devices --check over every scene in scenes/ at a small size, float and, where the device has
#      cl_khr_fp64, double: each image against the Embree path (at most 0.1% of pixels more than 2/255 apart);
#   2. the analytic and robustness subset of the test suite (RAYTREE_DEVICE selects the device): the hand-computed
#      pixels, ray counts, the `raytree cast` robustness cases (float32, packets, float64 where there is fp64) and
#      the packet/single-ray agreement;
#   3. under Oclgrind instead (a simulated GPU, slow): --check at 16x12 and a cast of 200 rays, with --check-api;
#      any Oclgrind report fails the run.
# Exit 1 if any device fails. Known driver faults that raytree refuses (README.md, "Devices") are reported as
# refusals, and the tests they would fail are named, not run. About 5 minutes on 2 cores with all four installed.
set -uo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
raytree=$build/raytree
tests=$build/tests/raytree_tests
for f in "$raytree" "$tests"; do
  [[ -x $f ]] || { echo "devices.sh: $f missing (build first: cmake --build $build)"; exit 2; }
done
start=$SECONDS
# Its own cache: the device profiles are measured and the kernels built once per build tree.
export XDG_CACHE_HOME=$PWD/$build/devices-cache
icd=$(mktemp -d)
logs=$(mktemp -d)
trap 'rm -rf "$icd" "$logs"' EXIT

# ---- which implementations are there ----
vendors=/etc/OpenCL/vendors
if [[ -f $vendors/pocl.icd ]]; then cp "$vendors/pocl.icd" "$icd/"; else echo "missing: PoCL (Debian pocl-opencl-icd)"; fi
intel=${RAYTREE_INTEL_OPENCL:-/opt/raytree-intel}
library_path=${LD_LIBRARY_PATH:-}
if [[ -f $intel/lib/libintelocl.so ]]; then
  echo "$intel/lib/libintelocl.so" >"$icd/intel.icd"
  # Its libraries (TBB, SVML, its compiler) must come first: with Debian's TBB loaded first it finds no device.
  export LD_LIBRARY_PATH=$intel/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
else
  echo "missing: Intel's CPU runtime ($intel/lib/libintelocl.so; bash .ci/install installs it from PyPI)"
fi
if [[ -f $vendors/rusticl.icd ]]; then
  cp "$vendors/rusticl.icd" "$icd/"
  export RUSTICL_ENABLE=llvmpipe
else
  echo "missing: Mesa's rusticl (Debian mesa-opencl-icd)"
fi
# Clover (Mesa's other ICD) lists a platform with no device: raytree must skip it, so it stays in the list.
[[ -f $vendors/mesa.icd ]] && cp "$vendors/mesa.icd" "$icd/"
# Other drivers' ICD files (bench/gpu_check.sh: NVIDIA's), from a folder.
[[ -n ${RAYTREE_EXTRA_ICDS:-} ]] && cp "$RAYTREE_EXTRA_ICDS"/*.icd "$icd/"
oclgrind=$(command -v oclgrind || true)
[[ -n $oclgrind ]] || echo "missing: Oclgrind (Debian oclgrind)"
export OCL_ICD_VENDORS=$icd

scenes=(scenes/*.json scenes/*.nff scenes/*.obj scenes/gltf/*/*.gltf scenes/gltf/*/*.glb)
filter='Backends/AnalyticPixels.*/0:Stats.*:Robustness.*:BvhPacket.*:-Robustness.NoNanOrInfinityInAnyScene'
failed=()
pass=0

run() {  # run NAME CMD...: runs CMD, keeps its output in the log, prints the last lines on failure
  local name=$1 t0=$SECONDS
  shift
  if "$@" >"$logs/out" 2>&1; then
    echo "  ok: $name ($((SECONDS - t0)) s)"
    pass=$((pass + 1))
    return 0
  fi
  echo "  FAILED: $name ($((SECONDS - t0)) s); its last lines:"
  tail -n 25 "$logs/out" | sed 's/^/    /'
  failed+=("$device_label: $name")
  return 1
}

mapfile -t devices < <("$raytree" devices 2>/dev/null | sed -n 's/^  device \([0-9]*:[0-9]*\): \(.*\)$/\1 \2/p')
((${#devices[@]})) || echo "no OpenCL device found through the ICDs above"
for line in "${devices[@]}"; do
  sel=${line%% *}
  name=${line#* }
  device_label="$sel $name"
  echo "== device $device_label"
  run "devices --check, every scene at 32x24" "$raytree" devices --check --device "$sel" "${scenes[@]}" --max-size 32x24
  sed -n 's/^  \(.*refused: .*\)$/  \1/p' "$logs/out" | cut -c1-160
  f=$filter
  if [[ $name == llvmpipe* ]]; then
    # rusticl before 23 renders refraction wrongly and raytree refuses it (README.md, "Devices"): these tests
    # render refraction. (The robustness cases skip its refused packets themselves, visibly.)
    skip=Robustness.CriticalAngleOnTheDevices:Robustness.NoTotalInternalReflectionOnTheFirstExitOfASphere
    echo "  refused on rusticl 22 (known fault), not run: ${skip//:/ }"
    f=$f:$skip
  fi
  run "tests: analytic pixels, stats, cast robustness, packets" env RAYTREE_DEVICE="$sel" "$tests" --gtest_filter="$f"
  grep -h "skipped: " "$logs/out" | sort -u | sed 's/^/  /' | head -5
done

if [[ -n $oclgrind ]]; then
  device_label="Oclgrind"
  echo "== device Oclgrind (simulated GPU; any report fails)"
  unset OCL_ICD_VENDORS RUSTICL_ENABLE
  export LD_LIBRARY_PATH=$library_path
  og=("$oclgrind" --check-api --log "$logs/oclgrind.log")
  rays=$logs/rays.txt
  awk 'BEGIN { for (i = 0; i < 200; ++i) printf "0 1 6 %.4f %.4f -1\n", (i % 20) / 20.0 - 0.5, int(i / 20) / 20.0 - 0.6 }' >"$rays"
  oclgrind_clean() { [[ ! -s $logs/oclgrind.log ]] || { echo "Oclgrind reported:"; head -40 "$logs/oclgrind.log"; return 1; }; }
  cast_agrees() {  # the OpenCL hits (prim ids, or miss) equal Embree's, float, packets and double
    "$raytree" cast scenes/whitted.json --rays "$rays" -o "$logs/embree.txt" --backend embree --quiet || return 1
    for mode in "" "--packets" "--precision double"; do
      # shellcheck disable=SC2086
      "${og[@]}" "$raytree" cast scenes/whitted.json --rays "$rays" -o "$logs/cl.txt" --quiet $mode || return 1
      oclgrind_clean || return 1
      cmp <(awk '{print $1 == "miss" ? "miss" : $2}' "$logs/embree.txt") \
        <(awk '{print $1 == "miss" ? "miss" : $2}' "$logs/cl.txt") || { echo "cast $mode differs from Embree"; return 1; }
    done
  }
  check_clean() {  # in one process (--device 0:0), so that one Oclgrind log holds every report
    "${og[@]}" "$raytree" devices --check --device 0:0 "${scenes[@]}" --max-size 16x12 && oclgrind_clean
  }
  run "devices --check, every scene at 16x12" check_clean
  run "cast: 200 rays, float, packets, double, against Embree" cast_agrees
fi

echo "device matrix: $pass passed, ${#failed[@]} failed ($((SECONDS - start)) s)"
for f in "${failed[@]}"; do echo "  failed: $f"; done
((${#failed[@]} == 0))
