#!/usr/bin/env bash
# bench/farm/render.sbatch: one frame on a Slurm cluster, as a job array of tiles and a merge job that waits for them
# (README.md, "A render farm"). Run it with bash on a login node, from the repository root (or set RAYTREE):
#
#   bash bench/farm/render.sbatch                 # submits the array (TILES tasks) and the merge (afterok)
#   bash bench/farm/render.sbatch resubmit 3,7    # after a tile failed or was cancelled: those tiles again, alone
#                                                 # (--array=3,7), and a new merge that waits for them
#
# Each task renders `raytree render SCENE --tile I/TILES --skip-existing` into PARTS/part_I.exr: a rerun of the whole
# array keeps every part that exists and is already this render's (same scene, settings and tile), and renders the
# rest; parts are written whole or not at all (a temporary file renamed into place). The merge job runs
# `raytree merge` over the parts there are: with one missing it fails naming it, and writes nothing. Compiled kernels
# (and device profiles) go to CACHE, one folder for every task; a first job (WARM) renders one pixel of the frame
# to fill it, and the array starts after it, so no task of the array builds kernels (hundreds of tasks starting at
# once would each build them, seconds each, before any had written the cache). Slurm runs this same file as the
# jobs (its first argument says which: warm, tile or merge).
#
# ---- what a user sets (or exports before running it) ----
SCENE=${SCENE:-scenes/whitted.json}          # the scene
TILES=${TILES:-16}                           # tasks of the array, one tile each
OUTPUT=${OUTPUT:-farm/frame.exr}             # the merged frame: .exr (with any AOV channels), .png or .hdr
RENDER_ARGS=${RENDER_ARGS:-}                 # more `raytree render` options, the same for every tile (--spp 4 ...)
DEVICES=${DEVICES:-}                         # --device of each task: empty for its default device, all, or a list
GPUS_PER_TASK=${GPUS_PER_TASK:-0}            # GPUs each task asks Slurm for (--gres=gpu:N); 0 asks for none
CPUS_PER_TASK=${CPUS_PER_TASK:-1}            # CPU cores each task asks for (PoCL and Embree use what they get)
PARTITION=${PARTITION:-}                     # the partition to submit to (empty: the cluster's default)
PARTS=${PARTS:-${OUTPUT%.*}.parts}           # where the parts, the task logs and the job ids go
CACHE=${CACHE:-$PWD/.raytree-farm-cache}     # the kernel cache every task shares (a folder all nodes see)
RAYTREE=${RAYTREE:-$PWD/build/raytree}       # the raytree binary (a path all nodes see)
WARM=${WARM:-1}                              # 1: fill the kernel cache with a one-pixel job before the array
HOLD=${HOLD:-0}                              # 1: submit the array held (scontrol release it; the tests do)
# ----

set -euo pipefail
export SCENE TILES OUTPUT RENDER_ARGS DEVICES PARTS CACHE RAYTREE
self=$(realpath "${BASH_SOURCE[0]}")

# The options every job on the render nodes takes.
node_args() {
  local a=(--cpus-per-task="$CPUS_PER_TASK")
  ((GPUS_PER_TASK > 0)) && a+=(--gres="gpu:$GPUS_PER_TASK")
  [[ -n $PARTITION ]] && a+=(--partition="$PARTITION")
  echo "${a[@]}"
}

submit_tiles() {  # submit_tiles ARRAY [AFTER]: the tasks of ARRAY (0-15, or 3,7), after job AFTER if given, then a
  # merge that waits for them
  # shellcheck disable=SC2207
  local args=(--parsable --job-name=raytree-tile --array="$1" --output="$PARTS/tile_%a.log" $(node_args))
  [[ -n ${2:-} ]] && args+=(--dependency="afterany:$2")
  ((HOLD)) && args+=(--hold)
  local array merge
  array=$(sbatch "${args[@]}" "$self" tile)
  array=${array%%;*}
  local margs=(--parsable --job-name=raytree-merge --dependency="afterok:$array" --output="$PARTS/merge.log")
  [[ -n $PARTITION ]] && margs+=(--partition="$PARTITION")
  merge=$(sbatch "${margs[@]}" "$self" merge)
  merge=${merge%%;*}
  echo "$array" > "$PARTS/array.jobid"
  echo "$merge" > "$PARTS/merge.jobid"
  echo "submitted: tiles $1 of $TILES as job $array, the merge as job $merge (afterok:$array) -> $OUTPUT"
}

case "${1:-submit}" in
  submit)
    [[ -x $RAYTREE ]] || { echo "render.sbatch: no $RAYTREE (build first, or set RAYTREE)" >&2; exit 2; }
    [[ -f $SCENE ]] || { echo "render.sbatch: no scene $SCENE" >&2; exit 2; }
    mkdir -p "$PARTS" "$CACHE" "$(dirname "$OUTPUT")"
    warm=""
    if ((WARM)); then
      # shellcheck disable=SC2046
      warm=$(sbatch --parsable --job-name=raytree-warm --output="$PARTS/warm.log" $(node_args) "$self" warm)
      warm=${warm%%;*}
      echo "submitted: the kernel cache's warm-up as job $warm"
    fi
    submit_tiles "0-$((TILES - 1))" "$warm"
    ;;
  resubmit)
    [[ -n ${2:-} ]] || { echo "usage: bash render.sbatch resubmit K[,K...]" >&2; exit 2; }
    # The old merge waits on tasks that did not succeed, which Slurm never satisfies: cancel it.
    [[ -f $PARTS/merge.jobid ]] && scancel "$(cat "$PARTS/merge.jobid")" 2> /dev/null || true
    submit_tiles "$2"
    ;;
  warm)
    export XDG_CACHE_HOME=$CACHE
    device=()
    [[ -n $DEVICES ]] && device=(--device "$DEVICES")
    # shellcheck disable=SC2086
    exec "$RAYTREE" render "$SCENE" -o "$PARTS/warm.exr" --region 0,0,1,1 "${device[@]}" $RENDER_ARGS
    ;;
  tile)
    i=${SLURM_ARRAY_TASK_ID:?the tile task runs as a Slurm array task}
    export XDG_CACHE_HOME=$CACHE
    device=()
    [[ -n $DEVICES ]] && device=(--device "$DEVICES")
    # shellcheck disable=SC2086  # RENDER_ARGS is a list of options
    exec "$RAYTREE" render "$SCENE" -o "$PARTS/part_$i.exr" --tile "$i/$TILES" --skip-existing "${device[@]}" $RENDER_ARGS
    ;;
  merge)
    shopt -s nullglob
    exec "$RAYTREE" merge "$PARTS"/part_*.exr -o "$OUTPUT"
    ;;
  *)
    echo "usage: bash render.sbatch [submit | resubmit K[,K...]]" >&2
    exit 2
    ;;
esac
