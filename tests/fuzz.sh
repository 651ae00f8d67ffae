#!/usr/bin/env bash
# tests/fuzz.sh [--runs N | --seconds S] [TARGET...]: builds the libFuzzer targets of tests/fuzz/ in build-fuzz/
# (clang, -DRAYTREE_FUZZ=ON) and runs each target (json nff obj ply gltf rays, or those named) for N executions
# (default 3000: the CI setting) or S seconds, from its seeds: tests/fuzz/corpus/TARGET/ and the files of
# scenes/ in its format. Fails if any target crashes, leaks, breaks a scene invariant, times out (one input
# over 10 s) or goes over 2 GB; the reproducer is then build-fuzz/artifacts/TARGET/crash-* (or leak-, timeout-,
# oom-). New inputs that found coverage accumulate in build-fuzz/corpus/TARGET/ from run to run.
set -euo pipefail
cd "$(dirname "$0")/.."
budget=(-runs=3000)
targets=()
while (($#)); do
  case "$1" in
    --runs) budget=(-runs="$2"); shift 2 ;;
    --seconds) budget=(-max_total_time="$2"); shift 2 ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1 (expected --runs N or --seconds S)" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
((${#targets[@]})) || targets=(json nff obj ply gltf rays)

mkdir -p build-fuzz
{ CC=clang CXX=clang++ cmake -S . -B build-fuzz -DRAYTREE_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo &&
  cmake --build build-fuzz -j2; } > build-fuzz/build.log 2>&1 || { cat build-fuzz/build.log; exit 1; }

# The files of scenes/ that each target reads.
seed_files() {
  case "$1" in
    json) ls scenes/*.json ;;
    nff) ls scenes/*.nff ;;
    obj) ls scenes/*.obj ;;
    ply) ls scenes/*.ply 2>/dev/null || true ;;
    gltf) find scenes/gltf -name '*.glb' -o -name '*.gltf' ;;
    rays) ;;
  esac
}

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1
failed=()
for t in "${targets[@]}"; do
  [[ -x build-fuzz/fuzz/fuzz_$t ]] || { echo "fuzz.sh: no target '$t'" >&2; exit 2; }
  seeds=build-fuzz/seeds/$t work=build-fuzz/corpus/$t art=build-fuzz/artifacts/$t
  rm -rf "$seeds" && mkdir -p "$seeds" "$work" "$art"
  cp tests/fuzz/corpus/"$t"/* "$seeds"/
  for f in $(seed_files "$t"); do cp "$f" "$seeds"/; done
  dict=(); [[ -f tests/fuzz/$t.dict ]] && dict=(-dict=tests/fuzz/$t.dict)
  log=build-fuzz/fuzz-$t.log
  start=$SECONDS
  if build-fuzz/fuzz/fuzz_"$t" "${budget[@]}" -seed=1 -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
       -artifact_prefix="$art"/ -print_final_stats=1 "${dict[@]}" "$work" "$seeds" > "$log" 2>&1; then
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    echo "fuzz_$t: ok, ${execs:-?} executions in $((SECONDS - start)) s"
  else
    echo "fuzz_$t: FAILED (log: $log; reproducer in $art/)"
    grep -E "^(==[0-9]+==ERROR|SUMMARY|fuzz: broken|.*deadly signal|.*uncaught|.*Timeout|.*out-of-memory)" "$log" | head -5 || true
    failed+=("$t")
  fi
done
((${#failed[@]} == 0)) || { echo "fuzz.sh: failed: ${failed[*]}"; exit 1; }
echo "fuzz.sh: all ${#targets[@]} targets clean"
