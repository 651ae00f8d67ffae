#!/usr/bin/env bash
# tests/slurm_farm.sh [BUILD_DIR]: the render farm (bench/farm/render.sbatch) on a private single-node Slurm cluster.
# It starts munged (its own key), slurmctld and slurmd with a configuration in a temporary folder, on two TCP ports
# nothing listens on, and:
#   1. submits a frame of scenes/whitted.json as an array of 4 tiles and a merge job (afterok), held; cancels tile 2
#      (scancel JOB_2) and makes tile 1 fail (a raytree that exits 1 once), then releases the array;
#   2. checks that the merge job never runs (Slurm: DependencyNeverSatisfied), that `raytree merge` on the parts
#      there are fails (exit 2) naming tiles 1 and 2, and that no temporary file is left among the parts;
#   3. resubmits tiles 1 and 2 alone (render.sbatch resubmit 1,2: --array=1,2 and a new merge) and checks that the
#      merged frame is the single render's, bit for bit;
#   4. reruns the whole array: every task keeps its part (--skip-existing: "kept"), and the merge succeeds again.
# Every wait is bounded (SLURM_TEST_TIMEOUT seconds each, default 120); every daemon it started is stopped by its
# PID on the way out. Without the Debian packages slurmctld, slurmd, slurm-client and munge, or without root, it
# prints "skipped: ..." and exits 77 (ctest: skipped, not passed). CI runs it through ctest (Farm.Slurm).
set -uo pipefail
cd "$(dirname "$0")/.."
build=$(realpath "${1:-build}")
timeout_s=${SLURM_TEST_TIMEOUT:-120}
skip() { echo "skipped: $*"; exit 77; }
for tool in munged slurmctld slurmd sbatch squeue scancel scontrol; do
  command -v "$tool" > /dev/null || skip "$tool missing (Debian packages slurmctld slurmd slurm-client munge: bash .ci/install)"
done
((EUID == 0)) || skip "the private Slurm cluster runs its daemons as root (SlurmUser=root)"
[[ -x $build/raytree ]] || { echo "slurm_farm.sh: no $build/raytree (build first)"; exit 2; }

dir=$(mktemp -d /tmp/raytree-slurm.XXXXXX)
chmod 755 "$dir"
pids=()
stop() {
  for f in slurmd slurmctld munged; do
    [[ -f $dir/$f.pid ]] || continue
    local pid
    pid=$(cat "$dir/$f.pid")
    kill "$pid" 2> /dev/null
    for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -0 "$pid" 2> /dev/null && kill -9 "$pid" 2> /dev/null
  done
  rm -rf "$dir"
}
trap stop EXIT
fail() {
  echo "FAILED: $*"
  for log in "$dir"/slurmctld.log "$dir"/slurmd.log "$dir"/out/frame.parts/*.log; do
    [[ -f $log ]] && { echo "---- $log"; tail -n 15 "$log"; }
  done
  exit 1
}

# Two free TCP ports (nothing listening), from a range Slurm's defaults (6817, 6818) are not in.
free_ports() {
  python3 - << 'EOF'
import random, socket
ports = []
while len(ports) < 2:
    p = random.randint(20000, 60000)
    if p in ports: continue
    s = socket.socket()
    try:
        s.bind(("", p)); ports.append(p)
    except OSError:
        pass
    finally:
        s.close()
print(*ports)
EOF
}
read -r ctld_port slurmd_port < <(free_ports)
host=$(hostname -s)

# ---- munge, with its own key ----
mkdir -p "$dir/munge" "$dir/state" "$dir/spool"
chmod 755 "$dir/munge"
dd if=/dev/urandom of="$dir/munge.key" bs=1024 count=1 status=none
chmod 400 "$dir/munge.key"
munged --force --socket="$dir/munge/munge.sock" --key-file="$dir/munge.key" --log-file="$dir/munged.log" \
  --pid-file="$dir/munged.pid" --seed-file="$dir/munged.seed" || fail "munged did not start"

# ---- slurmctld and slurmd ----
cat > "$dir/slurm.conf" << EOF
ClusterName=raytree-test
SlurmctldHost=$host
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.sock
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
MinJobAge=600
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=render Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$dir/slurm.conf
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"

# wait_for WHAT COMMAND...: runs COMMAND every 0.5 s until it succeeds, at most timeout_s seconds.
wait_for() {
  local what=$1 t0=$SECONDS
  shift
  until "$@" > /dev/null 2>&1; do
    ((SECONDS - t0 < timeout_s)) || fail "timed out after ${timeout_s}s waiting for $what"
    sleep 0.5
  done
}
node_idle() { sinfo -h -N -o %t | grep -qx 'idle'; }
wait_for "the node to come up" node_idle
jobs_done() { [[ -z $(squeue -h -j "$1" -o %i 2> /dev/null) ]]; }
job_field() { scontrol show job "$1" 2> /dev/null | tr ' ' '\n' | sed -n "s/^$2=//p" | head -n 1; }
echo "slurm: controller on port $ctld_port, slurmd on $slurmd_port, node $host ($(nproc) CPUs)"

# ---- the reference: one render of the whole frame ----
size="--width 96 --height 72"
"$build/raytree" render scenes/whitted.json -o "$dir/reference.exr" $size --quiet || fail "the reference render"

# A raytree that fails once for tile 1 (the task's exit code 1), then works.
cat > "$dir/flaky_raytree" << EOF
#!/usr/bin/env bash
if [[ " \$* " == *" --tile 1/4 "* && ! -f $dir/failed_once ]]; then
  touch $dir/failed_once; echo "flaky_raytree: failing tile 1 on purpose" >&2; exit 1
fi
exec $build/raytree "\$@"
EOF
chmod +x "$dir/flaky_raytree"

export SCENE=scenes/whitted.json TILES=4 OUTPUT=$dir/out/frame.exr RENDER_ARGS="$size"
export RAYTREE=$dir/flaky_raytree CACHE=${XDG_CACHE_HOME:-$dir/cache} CPUS_PER_TASK=1
parts=$dir/out/frame.parts
t_start=$SECONDS

# ---- 1. the array, held; tile 2 cancelled, tile 1 failing ----
HOLD=1 bash bench/farm/render.sbatch || fail "submitting"
array=$(cat "$parts/array.jobid") merge=$(cat "$parts/merge.jobid")
scancel "${array}_2" || fail "scancel ${array}_2"
echo "cancelled: ${array}_2 (scancel ${array}_2)"
scontrol release "$array" || fail "scontrol release $array"
wait_for "the array's tasks" jobs_done "$array"
reason=""
wait_for "the merge job to be refused" bash -c "scontrol show job $merge | grep -q 'DependencyNeverSatisfied'"
echo "merge job $merge: $(job_field "$merge" JobState), $(job_field "$merge" Reason)"
[[ -f $parts/part_0.exr && -f $parts/part_3.exr && ! -f $parts/part_1.exr && ! -f $parts/part_2.exr ]] ||
  fail "expected parts 0 and 3 only: $(ls "$parts")"
grep -q 'failing tile 1 on purpose' "$parts/tile_1.log" || fail "tile 1 did not fail as planned"
leftovers=$(find "$parts" -name '.*tmp*')
[[ -z $leftovers ]] || fail "temporary files left among the parts: $leftovers"

# ---- 2. merge on the incomplete set ----
out=$("$build/raytree" merge "$parts"/part_*.exr -o "$dir/incomplete.exr" 2>&1)
code=$?
echo "raytree merge (parts 0 and 3): exit $code: $out"
[[ $code == 2 ]] || fail "merge of an incomplete set exited $code, not 2"
[[ $out == *"missing tiles 1, 2 of 4"* ]] || fail "merge did not name the missing tiles 1 and 2"
[[ ! -e $dir/incomplete.exr ]] || fail "merge of an incomplete set wrote its output"

# ---- 3. tiles 1 and 2 alone, then the merge ----
bash bench/farm/render.sbatch resubmit 1,2 || fail "resubmitting tiles 1 and 2"
array2=$(cat "$parts/array.jobid") merge2=$(cat "$parts/merge.jobid")
wait_for "tiles 1 and 2 and the merge" jobs_done "$array2,$merge2"
[[ $(job_field "$merge2" JobState) == COMPLETED ]] || fail "merge job $merge2: $(job_field "$merge2" JobState)"
[[ $(job_field "$merge" JobState) == CANCELLED ]] || fail "the first merge job $merge was not cancelled"
same_pixels() {  # the two EXRs' bytes, their date stamps aside
  python3 - "$1" "$2" << 'EOF'
import re, sys
a, b = (re.sub(rb"\d{4}:\d\d:\d\d \d\d:\d\d:\d\d", b"", open(f, "rb").read()) for f in sys.argv[1:])
sys.exit(0 if a == b else 1)
EOF
}
same_pixels "$dir/reference.exr" "$OUTPUT" || fail "the merged frame differs from the single render"
echo "merged frame: the single render's, bit for bit ($(cat "$parts/merge.log" | tail -n 1))"

# ---- 4. a rerun of the whole array keeps every part ----
rm -f "$OUTPUT"
bash bench/farm/render.sbatch || fail "resubmitting the array"
array3=$(cat "$parts/array.jobid") merge3=$(cat "$parts/merge.jobid")
wait_for "the rerun" jobs_done "$array3,$merge3"
kept=$(grep -l '^kept ' "$parts"/tile_*.log | wc -l)
((kept == 4)) || fail "the rerun kept $kept of 4 parts"
same_pixels "$dir/reference.exr" "$OUTPUT" || fail "the rerun's frame differs from the single render"
echo "rerun: all 4 tasks kept their parts ($(head -n 1 "$parts/tile_0.log")); merged again"
echo "slurm_farm.sh: passed in $((SECONDS - t_start)) s of jobs"
